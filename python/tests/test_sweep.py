"""Sweep: the same points and the same lines as `halfstep sweep`."""

import json
import pickle

import halfstep as hs

SPECS = ["control.zmp_pid.kp.2.max=0.5:1.5:2", "control.fuzzy.output_scale=0.25,0.5"]


def cli_sweep(cli, tmp_path, *flags):
    out = tmp_path / "cli.jsonl"
    args = ["sweep"] + [a for s in SPECS for a in ("--param", s)] + list(flags) + ["-o", out]
    p = cli(*args)
    assert p.returncode == 0, p.stderr
    return out.read_text().splitlines(keepends=True)


def test_lines_equal_halfstep_sweep(cli, tmp_path):
    want = cli_sweep(cli, tmp_path, "--controllers", "pid,fuzzy", "-j", "2")
    sw = hs.Sweep(hs.Scenario.builtin("paper-pid"), SPECS, controllers=["pid", "fuzzy"])
    assert len(sw) == len(want) == 8
    got = sw.run(threads=2)
    assert sorted(got) == sorted(want)
    # In point order, whatever order the threads finished in; one thread gives the same text.
    assert [json.loads(l)["index"] for l in got] == list(range(8))
    assert sw.run(threads=1) == got
    assert len(sw.cache) == 1  # one body and gait: one reference for the whole sweep
    p = sw.point(5)
    assert p == {k: json.loads(got[5])[k] for k in ("index", "params", "controller")}


def test_random_sweep_and_shards_equal_the_cli(cli, tmp_path):
    want = cli_sweep(cli, tmp_path, "--random", "5", "--seed", "7", "--shard", "1/2")
    sw = hs.Sweep(hs.Scenario.builtin("paper-pid"), SPECS, random=5, seed=7)
    assert sw.indices("1/2") == [1, 3]
    assert sorted(sw.run(sw.indices("1/2"))) == sorted(want)
    shards = [i for k in range(3) for i in sw.indices(f"{k}/3")]
    assert sorted(shards) == sw.indices() == list(range(5))


def test_a_sweep_pickles_and_resumes(tmp_path):
    sw = hs.Sweep(hs.Scenario.builtin("paper-pid"), SPECS)
    again = pickle.loads(pickle.dumps(sw))
    assert again.run([2]) == sw.run([2])
    text = "".join(sw.run([0, 3]))
    done, keep = sw.resume(text + '{"index": 1', "out.jsonl")  # a torn last line is dropped
    assert done == [0, 3] and keep == len(text)
