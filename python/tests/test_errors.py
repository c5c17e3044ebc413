"""Bad input: Python raises ValueError with the message the CLI prints (after `halfstep: `)."""

import numpy as np
import pytest

import halfstep as hs
from conftest import ROOT, cli_error

KP = "control.zmp_pid.kp.2.max"
SWEEP_CASES = [
    # (--param specs, extra CLI flags, Sweep keyword arguments)
    (["x"], [], {}),  # no `=`
    ([f"{KP}=1:2:0"], [], {}),  # N < 1
    ([f"{KP}=2:1:3"], [], {}),  # START > STOP
    ([f"{KP}=-1,2"], [], {}),  # a value that fails validation
    (["control.zmp_pid.kp.2.mx=1:2:2"], [], {}),  # unknown path: names the nearest
    ([f"{KP}=1:2:2"], ["--controllers", "pid,pd"], {"controllers": ["pid", "pd"]}),
    ([f"{KP}=1:2:2"], ["--seed", "3"], {"seed": 3}),
]


@pytest.mark.parametrize("specs,flags,kwargs", SWEEP_CASES)
def test_sweep_errors_match_the_cli(cli, tmp_path, specs, flags, kwargs):
    args = ["sweep"] + [a for s in specs for a in ("--param", s)] + flags + ["-o", tmp_path / "o.jsonl"]
    want = cli_error(cli(*args))
    with pytest.raises(ValueError) as e:
        hs.Sweep(hs.Scenario.builtin("paper-pid"), specs, **kwargs)
    assert str(e.value) == want


@pytest.mark.parametrize("shard", ["3/3", "0/0", "1", "a/2"])
def test_shard_errors_match_the_cli(cli, tmp_path, shard):
    want = cli_error(cli("sweep", "--param", f"{KP}=1:2:2", "--shard", shard, "-o", tmp_path / "o.jsonl"))
    sw = hs.Sweep(hs.Scenario.builtin("paper-pid"), [f"{KP}=1:2:2"])
    with pytest.raises(ValueError) as e:
        sw.indices(shard)
    assert str(e.value) == want


def test_resume_of_a_file_that_is_no_sweep_matches_the_cli(cli, tmp_path):
    out = tmp_path / "other.jsonl"
    out.write_text("hello\n")
    want = cli_error(cli("sweep", "--param", f"{KP}=1:2:2", "-o", out, "--resume"))
    sw = hs.Sweep(hs.Scenario.builtin("paper-pid"), [f"{KP}=1:2:2"])
    with pytest.raises(ValueError) as e:
        sw.resume(out.read_text(), str(out))
    assert str(e.value) == want


def test_scenario_errors_match_the_cli(cli, tmp_path):
    missing = tmp_path / "missing.toml"
    with pytest.raises(ValueError) as e:
        hs.Scenario.load(missing)
    assert str(e.value) == cli_error(cli("run", missing))
    # A field out of range in a file: the message names file, line and field.
    bad = tmp_path / "bad.toml"
    text = (ROOT / "scenarios" / "paper-pid.toml").read_text().replace("zone_mm = 5.0", "zone_mm = -5.0")
    assert text != (ROOT / "scenarios" / "paper-pid.toml").read_text()
    bad.write_text(text)
    with pytest.raises(ValueError) as e:
        hs.Scenario.load(bad)
    assert str(e.value) == cli_error(cli("run", bad))
    # An unknown key.
    bad.write_text(text.replace("zone_mm = -5.0", "zone_mm = 5.0\nzone_m = 1.0"))
    with pytest.raises(ValueError) as e:
        hs.Scenario.load(bad)
    assert str(e.value) == cli_error(cli("run", bad))


def test_set_refuses_and_leaves_the_scenario_unchanged():
    sc = hs.Scenario.builtin("paper-pid")
    before = sc.to_toml()
    for path, value, part in [
        ("control.zmp_pid.kp.2.mx", 1.0, "nearest valid paths: control.zmp_pid.kp.2.max"),
        ("body.mass_kg", "heavy", "expected a number"),
        (KP, -1.0, "above max"),
        ("timing.substeps", 1.5, "integer"),
        ("body.mass_kg", float("nan"), "body.mass_kg"),
        ("control.zmp_pid.kp", 1.0, "not a value"),
    ]:
        with pytest.raises(ValueError, match=None) as e:
            sc.set(path, value)
        assert part in str(e.value), (path, str(e.value))
    assert sc.to_toml() == before
    with pytest.raises(TypeError):
        sc.set(KP, [1.0])


def test_other_bad_input_raises_value_error():
    sc = hs.Scenario.builtin("paper-pid")
    with pytest.raises(ValueError, match="possible values: baseline, zmp_only, pid, fuzzy"):
        hs.run(sc, "pd")
    with pytest.raises(ValueError, match="expected paper-pid or paper-fuzzy"):
        hs.Scenario.builtin("paper-pd")
    with pytest.raises(ValueError, match="field `q`"):
        hs.dynamics.rnea(np.zeros(53), np.zeros(54), np.zeros(54))
    with pytest.raises(ValueError, match="finite"):
        hs.dynamics.com(np.full(54, np.nan))
    with pytest.raises(ValueError, match="differs"):
        hs.dynamics.rnea(np.zeros((2, 54)), np.zeros((3, 54)), np.zeros((2, 54)))
    fis = hs.Fis.paper()
    with pytest.raises(ValueError, match="takes 2 inputs"):
        fis.eval(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="not finite"):
        fis.eval([0.0, np.inf])
    with pytest.raises(ValueError, match="no such file|No such file"):
        hs.Fis.load("/nonexistent/x.fis")
    sw = hs.Sweep(sc, [f"{KP}=1:2:2"])
    with pytest.raises(ValueError, match="has 2 points"):
        sw.run([5])
