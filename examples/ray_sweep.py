#!/usr/bin/env python3
"""`halfstep sweep` spread over a Ray cluster: the same points, the same lines.

    python examples/ray_sweep.py [SCENARIO] --param PATH=START:STOP:N ... [--param PATH=a,b,c]
        [--random N --seed S] [--controllers pid,fuzzy] -o FILE.jsonl [--resume]
        [--address ray://head:10001 | auto] [--num-cpus N] [--chunk K]

Without --address a local Ray instance is started on this machine (loopback only, no
dashboard, --num-cpus CPUs, default all). The driver builds the sweep's point list with the
halfstep package (`halfstep.Sweep`: the core's own parameter specs and validation, so a bad
--param fails here with the CLI's message), cuts it into chunks and hands them to one actor per
CPU; each actor keeps one `Sweep` (and so one reference cache) and runs its chunks through the
core's `run_point`, the function `halfstep sweep` runs. Lines are appended to FILE as chunks
finish (whole lines, flushed: a killed job loses only the chunks in flight, and --resume
completes it); at the end the file is rewritten in point order. Its lines are those of
`halfstep sweep` with the same arguments (tests/test_examples.py checks it).
"""

import argparse
import math
import os
import sys
import time
from pathlib import Path

import halfstep as hs


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scenario", nargs="?", help="scenario file (default: the built-in paper scenario)")
    p.add_argument("--param", action="append", default=[], metavar="PATH=VALUES",
                   help="PATH=START:STOP:N or PATH=a,b,c, as `halfstep sweep --param`; repeat for a product")
    p.add_argument("--random", type=int, metavar="N", help="N points of a Latin hypercube instead of the grid")
    p.add_argument("--seed", type=int, metavar="S", help="seed of --random")
    p.add_argument("--controllers", default="", help="comma-separated: baseline, zmp_only, pid, fuzzy")
    p.add_argument("-o", "--output", required=True, metavar="FILE.jsonl")
    p.add_argument("--resume", action="store_true", help="skip the points already in the output file")
    p.add_argument("--address", help="an existing Ray cluster (ray.init(address=...)); default: a local one")
    p.add_argument("--num-cpus", type=int, help="CPUs of the local Ray instance (default: all)")
    p.add_argument("--chunk", type=int, help="points per task (default: about 4 tasks per CPU)")
    return p.parse_args(argv)


def fail(msg):
    print(f"ray_sweep: {msg}", file=sys.stderr)
    sys.exit(2)


def make_sweep(a):
    sc = hs.Scenario.load(a.scenario) if a.scenario else hs.Scenario.builtin("paper-pid")
    ctl = [c for c in a.controllers.split(",") if c.strip()] or None
    return hs.Sweep(sc, a.param, controllers=ctl, random=a.random, seed=a.seed)


def todo_indices(sweep, out, resume):
    """The indices still to run; prepares the output file as `halfstep sweep -o` does."""
    if not out.exists():
        return sweep.indices()
    if not resume:
        fail(f"-o: {out} exists (--resume completes it; or remove it)")
    text = out.read_text()
    done, keep = sweep.resume(text, str(out))
    if keep < len(text.encode()):
        with open(out, "r+b") as f:
            f.truncate(keep)
    done = set(done)
    return [i for i in sweep.indices() if i not in done]


def start_ray(a):
    import ray

    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    if a.address:
        ray.init(address=a.address, logging_level="WARNING")
    else:
        ray.init(num_cpus=a.num_cpus or os.cpu_count(), include_dashboard=False,
                 _node_ip_address="127.0.0.1", logging_level="WARNING")
    return ray


def main(argv=None):
    a = parse_args(argv)
    try:
        sweep = make_sweep(a)
    except ValueError as e:
        fail(e)
    out = Path(a.output)
    try:
        todo = todo_indices(sweep, out, a.resume)
    except ValueError as e:
        fail(e)
    ray = start_ray(a)

    @ray.remote
    class Worker:
        """One Sweep per actor: its reference cache serves every chunk the actor runs."""

        def __init__(self, sweep):
            self.sweep = sweep

        def run(self, indices):
            return self.sweep.run(indices, threads=1)

    cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
    chunk = a.chunk or max(1, math.ceil(len(todo) / (4 * cpus)))
    chunks = [todo[i:i + chunk] for i in range(0, len(todo), chunk)]
    t0 = time.perf_counter()
    if chunks:
        pool = ray.util.ActorPool([Worker.remote(sweep) for _ in range(min(cpus, len(chunks)))])
        with open(out, "a") as f:
            for lines in pool.map_unordered(lambda w, c: w.run.remote(c), chunks):
                f.write("".join(lines))  # whole lines, then flush
                f.flush()
    elapsed = time.perf_counter() - t0
    ray.shutdown()
    # The whole file in point order (atomic: a temporary file, then rename).
    import json

    lines = out.read_text().splitlines(keepends=True) if out.exists() else []
    lines.sort(key=lambda l: json.loads(l)["index"])
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text("".join(lines))
    tmp.replace(out)
    print(f"ray_sweep: {len(todo)} runs in {len(chunks)} tasks on {cpus} CPUs in {elapsed:.1f} s; "
          f"{len(sweep) - len(todo)} already there; {len(lines)} lines in {out}")


if __name__ == "__main__":
    main()
