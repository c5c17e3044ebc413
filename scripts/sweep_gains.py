#!/usr/bin/env python3
"""Rerunnable sweep over the reconstructed (lost) cells of Tables 1-2, the fuzzy output scale
and the ZMP sensor's cut-off (issue 11, item 6). Every variant runs `halfstep compare --json` on
the paper scenario and on the four lateral/medial sign patterns of (9, 15, 16, 22) at 3 and 5 deg,
and is scored against the targets the tests assert:

  (a) every regulated run keeps balance wherever the baseline keeps it (4 patterns x 3, 5 deg),
  (b) zmp_only keeps the ZMP closer than the baseline (RMS and max) on the paper scenario,
  (c) pid and fuzzy end closer to the reference posture than zmp_only,
  (d) ZMP ringing (2nd-difference RMS) < 0.1 mm and lag-1 autocorrelation > 0 for zmp_only,
      pid and fuzzy on the paper scenario;
and reports whether the 5 deg disturbance is *small* (perturbed error diminishing) for any run.

Usage: scripts/sweep_gains.py [--bin target/release/halfstep] [--jobs 2] [--quick]
Prints one line per variant that passes (a)-(d), best first, then a summary.
"""
import argparse, itertools, json, os, re, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# As src/boundary.rs: the support ankle (9) and hip (15) roll either way, the twins follow.
PATTERNS = [(1, -1, 1, -1), (-1, 1, -1, 1), (1, 1, -1, -1), (-1, -1, 1, 1)]


def variant_toml(base, v, signs=None, amp=None):
    s = base
    s = re.sub(r"\[sensing\][^\[]*", "", s)
    s = s.replace("[control]\n", "[sensing]\nzmp_cutoff_hz = %g\nzmp_delay_samples = 1\n\n[control]\n" % v["fc"], 1)
    leg_max, leg_inc, leg_dec = v["leg_kp"]
    s = re.sub(r"kp = \[\n  \{ joints = \[7, 13\][^\n]*\n  \{ joints = \[9, 15\][^\n]*\n  \{ joints = \[28, 30\][^\n]*\n\]",
               "kp = [\n"
               f"  {{ joints = [7, 13], min = 0.0, max = {leg_max}, inc = {leg_inc}, dec = {leg_dec}, initial = 0.0 }},\n"
               f"  {{ joints = [9, 15], min = 0.0, max = {leg_max}, inc = {leg_inc}, dec = {leg_dec}, initial = 0.0 }},\n"
               f"  {{ joints = [28, 30], min = 0.0, max = {v['trunk_max']}, inc = 0.1, dec = 0.01, initial = 0.0 }},\n]", s)
    lp = "[control.local_pid]\n"
    i = s.index(lp)
    j = s.index("[control.fuzzy]")
    kp_inc, kp_dec = v["loc_kp"]
    joints = "[7, 9, 13, 15, 28, 30]"
    s = s[:i] + lp + (
        f"kp = [{{ joints = {joints}, min = 0.0, max = 200.0, inc = {kp_inc}, dec = {kp_dec}, initial = 0.0 }}]\n"
        f"ki = [{{ joints = {joints}, min = 0.0, max = {v['loc_ki_max']}, inc = 0.0005, dec = 0.05, initial = 0.0 }}]\n"
        f"kd = [{{ joints = {joints}, min = 0.0, max = 2.0, inc = 0.002, dec = 0.02, initial = 0.0 }}]\n\n") + s[j:]
    s = re.sub(r"output_scale = [0-9.]+", "output_scale = %g" % v["fz_out"], s)
    s = re.sub(r"zone_hysteresis_mm = [0-9.]+\n", "", s)
    s = s.replace("zone_mm = 5.0\n", "zone_mm = 5.0\nzone_hysteresis_mm = %g\n" % v.get("hyst", 0.0), 1)
    s = re.sub(r"k_fuzzy = \{ joints = \[\], min = 0.1, max = 1.0, inc = 0.025, dec = 0.05, initial = [0-9.]+ \}",
               "k_fuzzy = { joints = [], min = 0.1, max = 1.0, inc = 0.025, dec = 0.05, initial = %g }" % v.get("kf0", 1.0), s)
    if signs is not None:
        block = "[perturbation.offsets_deg]\n" + "".join(
            '"%d" = %g\n' % (jn, sg * amp) for jn, sg in zip((9, 15, 16, 22), signs))
        s = re.sub(r'\[perturbation\.offsets_deg\]\n(?:"\d+" = [^\n]*\n)+', block, s)
    return s


def compare(binary, text):
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(text)
        path = f.name
    try:
        out = subprocess.run([binary, "compare", path, "--json"], capture_output=True, text=True)
        if out.returncode != 0:
            return None
        return json.loads(out.stdout)
    finally:
        os.unlink(path)


def score(binary, base, v):
    d = compare(binary, variant_toml(base, v))
    if d is None:
        return None
    reg = ["zmp_only", "pid", "fuzzy"]
    ok_d = all(d[k]["zmp_ringing_mm"] < 0.1 and d[k]["zmp_step_lag1"] > 0 for k in reg)
    b, z = d["baseline"], d["zmp_only"]
    ok_b = z["zmp_dev_rms_mm"] < b["zmp_dev_rms_mm"] and z["zmp_dev_max_mm"] < b["zmp_dev_max_mm"]
    ok_c = all(d[k]["final_joint_error_deg"] < z["final_joint_error_deg"] for k in ("pid", "fuzzy"))
    bal = all(d[k]["balance_kept"] for k in reg)
    return dict(v=v, d=d, ok_b=ok_b, ok_c=ok_c, ok_d=ok_d, bal=bal,
                ring=max(d[k]["zmp_ringing_mm"] for k in reg),
                small=[k for k in d if isinstance(d[k], dict) and d[k].get("perturbed_error_diminishing")])


def patterns_ok(binary, base, v):
    bad = []
    for signs in PATTERNS:
        for amp in (3.0, 5.0):
            d = compare(binary, variant_toml(base, v, signs, amp))
            if d is None:
                bad.append((signs, amp, "error"))
                continue
            if d["baseline"]["balance_kept"]:
                for k in ("zmp_only", "pid", "fuzzy"):
                    if not d[k]["balance_kept"]:
                        bad.append((signs, amp, k))
    return bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/halfstep"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="a few variants only")
    a = ap.parse_args()
    base = open(os.path.join(ROOT, "scenarios/paper-pid.toml")).read()
    # The shipped choice (scenarios/paper-pid.toml) is fc 20, leg_kp (0.1, 0.001, 0.0001),
    # trunk_max 1, loc_kp (0.01, 0.02), loc_ki_max 0, fz_out 0.5, hyst 2, kf0 0.1.
    grid = dict(
        fc=[20.0, 30.0],
        # (max, inc, dec) of Table 1's leg rows; (0.1, 0.1, 0.01) has the paper's inc/dec.
        leg_kp=[(0.1, 0.1, 0.01), (0.1, 0.001, 0.0001), (0.05, 0.001, 0.0001)],
        trunk_max=[1.0, 10.0],
        loc_kp=[(0.1, 2.0), (0.01, 0.02)],
        loc_ki_max=[0.0, 5.0],
        fz_out=[0.25, 0.5, 1.5],
        hyst=[0.0, 2.0],
        kf0=[0.1, 1.0],
    )
    keys = list(grid)
    variants = [dict(zip(keys, c)) for c in itertools.product(*grid.values())]
    if a.quick:
        variants = variants[:: max(1, len(variants) // 8)]
    with ThreadPoolExecutor(a.jobs) as ex:
        res = [r for r in ex.map(lambda v: score(a.bin, base, v), variants) if r]
    passing = [r for r in res if r["ok_b"] and r["ok_c"] and r["ok_d"] and r["bal"]]
    passing.sort(key=lambda r: (r["d"]["fuzzy"]["perturbed_error_final_deg"], r["ring"]))
    print(f"{len(res)} variants run; {len(passing)} pass (b), (c), (d) and keep balance on the paper scenario")
    shown = 0
    for r in passing:
        if shown >= 8:
            break
        bad = patterns_ok(a.bin, base, r["v"])
        d = r["d"]
        print(json.dumps(r["v"]), "| ring %.3f | final perturbed pid %.1f fuzzy %.1f deg | small: %s | (a) %s"
              % (r["ring"], d["pid"]["perturbed_error_final_deg"], d["fuzzy"]["perturbed_error_final_deg"],
                 r["small"] or "none", "ok" if not bad else "fails %s" % bad))
        shown += 1
    fails = {}
    for r in res:
        for k in ("ok_b", "ok_c", "ok_d", "bal"):
            fails[k] = fails.get(k, 0) + (not r[k])
    print("failures per target over all variants:", fails)


if __name__ == "__main__":
    main()
