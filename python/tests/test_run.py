"""run / compare from Python against the CLI's JSON and the golden file; array shapes and units."""

import csv
import io
import json
import math

import numpy as np
import pytest

import halfstep as hs
from conftest import ROOT


def strip_version(d):
    d = dict(d)
    d.pop("halfstep_version")
    return d


@pytest.mark.parametrize("controller", [None, "baseline", "zmp_only", "pid", "fuzzy"])
def test_run_metrics_equal_the_cli_json(cli_json, controller):
    sc = hs.Scenario.builtin("paper-pid")
    rec = hs.run(sc, controller)
    args = ["run", "--json"] + (["--controller", controller] if controller else [])
    assert rec.metrics == cli_json(*args)
    assert rec.controller == (controller or "pid")


def test_run_of_a_scenario_file_equals_the_cli(cli_json):
    path = ROOT / "scenarios" / "paper-fuzzy.toml"
    sc = hs.Scenario.load(path)
    assert sc.controller == "fuzzy"
    assert hs.run(sc).metrics == cli_json("run", path, "--json")
    # The built-in copy is the same scenario.
    assert hs.Scenario.builtin("paper-fuzzy").hash == sc.hash


def test_compare_equals_the_golden_file_and_the_cli(cli_json):
    got = hs.compare(hs.Scenario.builtin("paper-pid"))
    golden = json.loads((ROOT / "tests" / "golden" / "compare.json").read_text())
    assert strip_version(got) == strip_version(golden)
    assert got == cli_json("compare", "--json")
    assert got["halfstep_version"] == hs.__version__


def test_an_edited_scenario_runs_as_its_toml_does_in_the_cli(cli_json, tmp_path):
    sc = hs.Scenario.builtin("paper-pid")
    sc.set("control.zmp_pid.kp.2.max", 0.5)
    sc.set("perturbation.offsets_deg.9", 3)
    path = tmp_path / "edited.toml"
    sc.save(path)
    want = cli_json("run", path, "--json")
    assert hs.run(sc).metrics == want
    assert want["scenario_hash"] == sc.hash
    assert hs.Scenario.load(path) == sc


def test_arrays_have_the_documented_shapes_and_units(cli, tmp_path):
    sc = hs.Scenario.builtin("paper-pid")
    rec = hs.run(sc)
    n = rec.samples
    assert n == len(rec) > 100
    for name, shape in [("t", (n,)), ("q", (n, 54)), ("v", (n, 54)), ("q_ref", (n, 54)),
                        ("u", (n, 54)), ("u_ref", (n, 54)), ("du_zmp", (n, 54)),
                        ("du_local", (n, 54)), ("zmp", (n, 2)), ("zmp_sensed", (n, 2)),
                        ("zmp_ref", (n, 2)), ("com", (n, 3)), ("com_vel", (n, 3)),
                        ("capture_point", (n, 2)), ("capture_point_ref", (n, 2))]:
        a = getattr(rec, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64, name
        assert a.shape == shape, (name, a.shape)
        assert np.all(np.isfinite(a)), name
    # The gains: NaN where not defined (k_fuzzy in a PID run).
    assert rec.gains.shape == (n, len(rec.gain_names))
    k = rec.gain_names.index("k_fuzzy")
    assert np.all(np.isnan(rec.gains[:, k]))
    assert np.all(np.isfinite(np.delete(rec.gains, k, axis=1)))
    # Seconds: the control sample, and the last sample at the metrics' duration.
    assert np.allclose(np.diff(rec.t), sc.sample_s)
    assert rec.t[-1] == pytest.approx(rec.metrics["duration_s"])
    # Radians: the perturbation is +5 deg at joint 9 (index 8) at t = 0.
    assert rec.q[0, 8] - rec.q_ref[0, 8] == pytest.approx(math.radians(5.0))
    # Metres: the CoM stands about 0.9 m high; the ZMP stays within the 0.26 m sole.
    assert 0.8 < rec.com[0, 2] < 1.0
    assert np.all(np.abs(rec.zmp) < 0.3)
    # u is the sum of its terms.
    assert np.allclose(rec.u, rec.u_ref + rec.du_zmp + rec.du_local)
    assert rec.reach_region.ndim == 2 and rec.reach_region.shape[1] == 2
    # ω = √(g / z_c) of a CoM height between 0.75 and 1.1 m, in 1/s.
    assert math.sqrt(9.81 / 1.1) < rec.omega < math.sqrt(9.81 / 0.75)
    # The arrays are the CLI's recording: its CSV, column by column (printed with 9 digits).
    path = tmp_path / "run.csv"
    p = cli("run", "--csv", path)
    assert p.returncode == 0, p.stderr
    rows = [r for r in csv.reader(io.StringIO(path.read_text())) if r and not r[0].startswith("#")]
    head, body = rows[0], rows[1:]
    assert len(body) == n

    def column(name):
        k = head.index(name)
        return np.array([float(r[k]) for r in body])

    assert np.allclose(column("t_s"), rec.t, rtol=0, atol=1e-6)
    for j in (1, 9, 28, 54):
        assert np.allclose(column(f"q{j:02}_rad"), rec.q[:, j - 1], rtol=1e-8, atol=1e-12)
    assert np.allclose(column("zmp_x_m"), rec.zmp[:, 0], rtol=1e-8, atol=1e-12)
    assert np.allclose(column("com_z_m"), rec.com[:, 2], rtol=1e-8, atol=1e-12)


def test_the_reference_cache_gives_the_same_run():
    sc = hs.Scenario.builtin("paper-fuzzy")
    cache = hs.ReferenceCache()
    a = hs.run(sc, cache=cache)
    b = hs.run(sc.with_values({"control.fuzzy.output_scale": 0.25}), cache=cache)
    assert len(cache) == 1
    assert a.metrics == hs.run(sc).metrics
    assert b.metrics != a.metrics
