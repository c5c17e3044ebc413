"""The examples: the Ray sweep equals `halfstep sweep`, the tuner improves on the shipped
scenario and writes a file the CLI runs, the heat map draws a sweep's grid."""

import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest

import halfstep as hs
from conftest import ROOT

EXAMPLES = ROOT / "examples"
SPECS = ["control.zmp_pid.kp.2.max=0.5:1.5:3", "control.fuzzy.output_scale=0.25,0.5"]


def example(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def python(*args, timeout=300):
    p = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, cwd=ROOT)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def test_ray_sweep_writes_the_lines_of_halfstep_sweep(cli, tmp_path):
    params = [a for s in SPECS for a in ("--param", s)]
    want = tmp_path / "cli.jsonl"
    p = cli("sweep", ROOT / "scenarios" / "paper-fuzzy.toml", *params, "--controllers", "pid,fuzzy",
            "-o", want)
    assert p.returncode == 0, p.stderr
    want_lines = want.read_text().splitlines(keepends=True)
    out = tmp_path / "ray.jsonl"
    args = [EXAMPLES / "ray_sweep.py", ROOT / "scenarios" / "paper-fuzzy.toml", *params,
            "--controllers", "pid,fuzzy", "--num-cpus", "2", "--chunk", "2", "-o", out]
    python(*args)
    got = out.read_text().splitlines(keepends=True)
    assert len(got) == 12
    assert sorted(got) == sorted(want_lines)
    assert [json.loads(l)["index"] for l in got] == list(range(12))  # written in point order
    # A killed run (4 whole lines and a torn one) completed with --resume: the same file.
    out.write_text("".join(got[:4]) + got[4][:50])
    python(*args, "--resume")
    assert out.read_text().splitlines(keepends=True) == got


def test_ray_sweep_refuses_bad_input_with_the_cli_message(cli, tmp_path):
    bad = "control.zmp_pid.kp.2.max=2:1:3"
    p = subprocess.run([sys.executable, EXAMPLES / "ray_sweep.py", "--param", bad, "-o", tmp_path / "o"],
                       capture_output=True, text=True, cwd=ROOT)
    want = cli("sweep", "--param", bad, "-o", tmp_path / "o2").stderr.strip().removeprefix("halfstep: ")
    assert p.returncode == 2
    assert p.stderr.strip() == f"ray_sweep: {want}"


def test_tuning_beats_the_shipped_scenario_and_writes_a_runnable_file(cli_json, tmp_path):
    out = tmp_path / "tuned.toml"
    s = json.loads(python(EXAMPLES / "tune_fuzzy.py", "--trials", "30", "--seed", "0", "-o", out, "--json"))
    assert s["trials"] == 30
    start = example("tune_fuzzy").objective_of(hs.run(hs.Scenario.builtin("paper-fuzzy")).metrics)
    assert s["start_objective"] == pytest.approx(start)
    assert s["best_objective"] < s["start_objective"]
    # The written file is a scenario the CLI runs, with the best trial's result.
    m = cli_json("run", out, "--json")
    assert example("tune_fuzzy").objective_of(m) == pytest.approx(s["best_objective"])
    assert m == s["best_metrics"]


def test_the_heat_map_draws_the_sweep_grid(tmp_path):
    sw = hs.Sweep(hs.Scenario.builtin("paper-fuzzy"),
                  ["control.fuzzy.error_scale=0.5:2:3", "control.fuzzy.output_scale=0.25,1"])
    lines = sw.run(threads=2)
    path = tmp_path / "s.jsonl"
    path.write_text("".join(lines))
    hm = example("heatmap")
    rows = hm.read_lines(path)
    xs, ys, values, lost, rings = hm.grid(rows, "control.fuzzy.output_scale", "control.fuzzy.error_scale",
                                          "perturbed_error_final_deg", ringing_mm=0.1)
    assert xs == [0.25, 1] and ys == [0.5, 1.25, 2.0]
    assert values.shape == (3, 2) and not lost.any()
    assert rings.tolist() == [[r["zmp_ringing_mm"] > 0.1 for r in rows[k * 2:k * 2 + 2]] for k in range(3)]
    for r in rows:
        i, j = ys.index(r["params"]["control.fuzzy.error_scale"]), xs.index(r["params"]["control.fuzzy.output_scale"])
        assert values[i, j] == r["perturbed_error_final_deg"]
    png = tmp_path / "h.png"
    hm.main([str(path), "-o", str(png)])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    with pytest.raises(ValueError, match="not in the sweep"):
        hm.grid(rows, "body.mass_kg", "control.fuzzy.error_scale", "effort")
