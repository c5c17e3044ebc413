#!/usr/bin/env python3
"""Two Python threads against one: N runs of paper-fuzzy (reference from a shared cache) on
one thread, then split over two threads, back to back, `--repeat` times.

    python python/bench/bench_threads.py [--runs 20] [--repeat 3]

The GIL is released while the core runs, so on two free cores two threads take about half the
time of one (on a shared machine, less gain).
"""

import argparse
import threading
import time

import halfstep as hs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    sc = hs.Scenario.builtin("paper-fuzzy")
    cache = hs.ReferenceCache()
    hs.run(sc, cache=cache)

    def runs(n):
        for _ in range(n):
            hs.run(sc, cache=cache)

    for _ in range(a.repeat):
        t0 = time.perf_counter()
        runs(a.runs)
        one = time.perf_counter() - t0
        threads = [threading.Thread(target=runs, args=(a.runs // 2,)) for _ in range(2)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        two = time.perf_counter() - t0
        print(f"{a.runs} runs: one thread {one:.3f} s, two threads {two:.3f} s ({one / two:.2f}x)")


if __name__ == "__main__":
    main()
