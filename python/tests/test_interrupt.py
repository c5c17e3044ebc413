"""Ctrl-C (SIGINT) interrupts a long `run` and `Sweep.run` within a second, with the GIL
released, and raises KeyboardInterrupt (issue 21, item 4). Each case runs in a child Python
process that is sent SIGINT once it has started the long call; the child reports how it ended."""

import os
import signal
import subprocess
import sys
import time

import pytest

# The child: builds the long call named by argv[1], says "started", makes the call; prints
# "interrupted" and exits 7 on KeyboardInterrupt, "finished" and exits 0 otherwise.
CHILD = r"""
import sys, time
import halfstep as hs
what = sys.argv[1]
sc = hs.Scenario.builtin("paper-pid")
if what == "run":
    # About 7 s of simulation (measured at load 9): a 0.25 ms sample with 100 RK4 substeps,
    # to the end of the half-step (its reference is solved in the first tenths of a second).
    sc.set("timing.sample_s", 0.00025)
    sc.set("timing.substeps", 100)
    sc.set("timing.end_at_touchdown", False)
    call = lambda: hs.run(sc)
else:
    threads = 1 if what == "sweep1" else 2
    sweep = hs.Sweep(sc, ["control.zone_mm=10:60:3000"])
    sweep.run([0])  # the reference, solved before "started"
    call = lambda: sweep.run(threads=threads)
print("started", flush=True)
t0 = time.monotonic()
try:
    call()
    print("finished %.2f" % (time.monotonic() - t0), flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(7)
"""


def interrupt(what: str, after_s: float = 1.0):
    """Runs the child on `what`, sends SIGINT `after_s` after it started the call; returns
    (exit code, its output, seconds from the signal to its exit)."""
    p = subprocess.Popen([sys.executable, "-c", CHILD, what], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    assert line.strip() == "started", (line, p.stderr.read() if p.poll() is not None else "")
    time.sleep(after_s)
    assert p.poll() is None, "the call ended before the signal: nothing was tested"
    os.kill(p.pid, signal.SIGINT)
    t0 = time.monotonic()
    out, err = p.communicate(timeout=60)
    return p.returncode, out + err, time.monotonic() - t0


@pytest.mark.parametrize("what", ["run", "sweep1", "sweep2"])
def test_ctrl_c_interrupts_within_a_second(what):
    rc, out, s = interrupt(what)
    print(f"{what}: exited {s:.2f} s after SIGINT")
    assert rc == 7 and "interrupted" in out, out
    assert s < 1.0, f"{what}: {s:.2f} s from SIGINT to exit"


def test_after_an_interrupted_sweep_the_next_one_runs_whole():
    """The stop request the interruption gave the core is cleared: the same process sweeps on."""
    code = CHILD.replace('print("interrupted", flush=True)\n    sys.exit(7)',
                         'lines = sweep.run([0, 1, 2], threads=2)\n'
                         '    print("interrupted", len(lines), flush=True)\n    sys.exit(7)')
    p = subprocess.Popen([sys.executable, "-c", code, "sweep2"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)
    assert p.poll() is None, "the sweep ended before the signal: nothing was tested"
    os.kill(p.pid, signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 7 and "interrupted 3" in out, out + err
