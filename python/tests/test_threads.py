"""The GIL is released while the core runs: two Python threads' runs overlap in time."""

import threading
import time

import halfstep as hs


def test_two_threads_run_at_once():
    sc = hs.Scenario.builtin("paper-pid")
    cache = hs.ReferenceCache()
    hs.run(sc, cache=cache)  # solve the reference once, outside the timing
    recs = []

    def work():
        recs.append(hs.run(sc, "fuzzy", cache=cache))

    for _attempt in range(3):
        recs.clear()
        threads = [threading.Thread(target=work) for _ in range(2)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        wall = time.perf_counter() - t0
        inside = sum(r.core_s for r in recs)
        # With the GIL held the two runs are serial and the wall time is at least the sum of
        # the times spent inside the core; released, they overlap (on one core too).
        if wall < 0.9 * inside:
            break
    assert len(recs) == 2 and recs[0].metrics == recs[1].metrics
    assert wall < 0.9 * inside, (wall, [r.core_s for r in recs])


def test_a_python_thread_keeps_running_during_a_run():
    sc = hs.Scenario.builtin("paper-pid")
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    rec = hs.run(sc)
    t1 = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if t0 < x < t1]
    # The run takes ~50+ ms; a held GIL would allow no tick at all inside it.
    assert rec.core_s > 0.02
    assert len(during) >= 5, len(during)


def test_a_scenario_can_be_edited_while_a_thread_runs_it():
    sc = hs.Scenario.builtin("paper-pid")
    want = hs.run(sc).metrics
    out = []
    t = threading.Thread(target=lambda: out.append(hs.run(sc)))
    t.start()
    edits = 0
    kp = sc.get("control.zmp_pid.kp.2.max")
    while t.is_alive():
        # Writes (of the same value, so the run's result does not depend on the race): a borrow
        # held across the GIL release would make these raise "Already borrowed".
        sc.set("control.zmp_pid.kp.2.max", kp)
        edits += 1
    t.join()
    assert edits > 0 and out[0].metrics == want
