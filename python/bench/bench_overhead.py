#!/usr/bin/env python3
"""The Python package's overhead per `run`: the wall time of `halfstep.run(...)` seen from
Python against the time the core itself spent on the same run (`Recording.core_s`, measured
inside the core call: model, reference, simulation, metrics, run --json object).

    python python/bench/bench_overhead.py [--runs 40] [--json]

Overhead = (Python wall − core time) / core time, per run; the median and the 90th percentile
over the runs are reported, for a run that solves its reference (what `halfstep run` does) and
for one that takes it from a ReferenceCache (the sweep's and the tuner's case, the shortest
core time and so the largest relative overhead). Target: < 5 %. Reading every array once
(`q`, `zmp`, `com`, ...: copies into NumPy) is timed apart: it is not part of `run`.
"""

import argparse
import json
import statistics
import time

import halfstep as hs

ARRAYS = ["t", "q", "v", "q_ref", "u", "u_ref", "du_zmp", "du_local", "gains", "zmp",
          "zmp_sensed", "zmp_ref", "com", "com_vel", "capture_point", "capture_point_ref"]


def measure(sc, controller, runs, cache):
    over, wall, core = [], [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        rec = hs.run(sc, controller, cache=cache)
        w = time.perf_counter() - t0
        over.append((w - rec.core_s) / rec.core_s)
        wall.append(w)
        core.append(rec.core_s)
    return over, wall, core, rec


def pct(x, p):
    x = sorted(x)
    return x[min(len(x) - 1, int(round(p * (len(x) - 1))))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    sc = hs.Scenario.builtin("paper-fuzzy")
    warm = hs.run(sc)  # warm up: imports (NumPy's on the first array), first allocations
    for name in ARRAYS:
        getattr(warm, name)
    out = {}
    for label, cache in [("with the reference solve", None), ("reference from a cache", hs.ReferenceCache())]:
        if cache is not None:
            hs.run(sc, cache=cache)
        over, wall, core, rec = measure(sc, "fuzzy", a.runs, cache)
        out[label] = {
            "runs": a.runs,
            "core_ms_median": statistics.median(core) * 1e3,
            "python_ms_median": statistics.median(wall) * 1e3,
            "overhead_pct_median": statistics.median(over) * 100,
            "overhead_pct_p90": pct(over, 0.9) * 100,
        }
    t0 = time.perf_counter()
    for name in ARRAYS:
        getattr(rec, name)
    out["reading all 16 arrays once (after NumPy's import), ms"] = (time.perf_counter() - t0) * 1e3
    if a.json:
        print(json.dumps(out))
        return
    for label, r in out.items():
        if isinstance(r, dict):
            print(f"{label}: core {r['core_ms_median']:.2f} ms, from Python {r['python_ms_median']:.2f} ms "
                  f"(median of {r['runs']}); overhead median {r['overhead_pct_median']:.2f} %, "
                  f"p90 {r['overhead_pct_p90']:.2f} %")
        else:
            print(f"{label}: {r:.3f}")


if __name__ == "__main__":
    main()
