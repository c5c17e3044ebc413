#!/usr/bin/env python3
"""Ablation of the three changes that removed the ZMP ringing (issue 11): slow schedule ramps
(Table 1 leg rows, Table 2 kp/ki, fuzzy output scale and k_fuzzy start), the ZMP sensor's
20 Hz low-pass + 1-sample delay, and the zone test's 2 mm hysteresis. Each is turned off in turn
on the shipped paper scenario; prints ringing (2nd-difference RMS, mm) / lag-1 autocorrelation
for zmp_only, pid, fuzzy, and the final perturbed-joint error (deg) of all four runs.

Usage: scripts/ringing_ablation.py [path/to/halfstep]"""
import itertools, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target/release/halfstep")
base = open(os.path.join(ROOT, "scenarios/paper-pid.toml")).read()


def must_replace(s, a, b):
    assert a in s, a
    return s.replace(a, b)


print("slow-ramps filter hysteresis | ring mm / lag-1: zmp_only  pid  fuzzy | final perturbed error (deg): baseline zmp_only pid fuzzy")
for slow, filt, hyst in itertools.product([1, 0], [1, 0], [1, 0]):
    s = base
    if not filt:
        s = must_replace(s, "zmp_cutoff_hz = 20.0\nzmp_delay_samples = 1", "zmp_delay_samples = 0")
    if not hyst:
        s = must_replace(s, "zone_hysteresis_mm = 2.0", "zone_hysteresis_mm = 0.0")
    if not slow:  # the schedules as they were before issue 11
        s = must_replace(s, "max = 0.1, inc = 0.001, dec = 0.0001", "max = 0.1, inc = 0.1, dec = 0.01")
        s = must_replace(s, "max = 200.0, inc = 0.01, dec = 0.02", "max = 200.0, inc = 0.1, dec = 2.0")
        s = must_replace(s, "min = 0.0, max = 0.0, inc = 0.0005", "min = 0.0, max = 5.0, inc = 0.0005")
        s = must_replace(s, "output_scale = 0.5", "output_scale = 1.5")
        s = must_replace(s, "dec = 0.05, initial = 0.1 }", "dec = 0.05, initial = 1.0 }")
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(s)
    out = subprocess.run([BIN, "compare", f.name, "--json"], capture_output=True, text=True, check=True)
    os.unlink(f.name)
    d = json.loads(out.stdout)
    ring = "  ".join("%.3f/%+.2f" % (d[k]["zmp_ringing_mm"], d[k]["zmp_step_lag1"]) for k in ("zmp_only", "pid", "fuzzy"))
    err = " ".join("%.1f" % d[k]["perturbed_error_final_deg"] for k in ("baseline", "zmp_only", "pid", "fuzzy"))
    print(f"{slow:^10} {filt:^6} {hyst:^10} | {ring} | {err}")
