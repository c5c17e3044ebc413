#!/usr/bin/env python3
"""Peer test of halfstep's fuzzy engine against files no one here wrote (issue 14).

1. fuzzylite: every .fll/.fld pair shipped in the pyfuzzylite wheel (found where pip put it;
   nothing is copied into this repository): each file loads, or fails with a one-line error
   naming an unsupported feature; a loaded one matches the dataset to 1e-3 of each output's
   range (NaN where the dataset has NaN).
2. Octave (fuzzy-logic-toolkit, Debian): evalfis against `halfstep fis batch` at 200 random
   points each, to 1e-6 of each output's range, on the toolkit's demo .fis files and on the
   .fis export (`halfstep fis convert`) of every pyfuzzylite example MATLAB's format can express.

Usage: scripts/peer_fuzzy.py [--halfstep target/release/halfstep] [--json OUT]
Missing peers are skipped with a message, or fail when HALFSTEP_REQUIRE_PEERS=1 (CI).
Exit status 1 when any check fails.
"""
import argparse
import glob
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

REQUIRE = os.environ.get("HALFSTEP_REQUIRE_PEERS") == "1"
# The counts reached when this suite was written (pyfuzzylite 8.0.6, fuzzy-logic-toolkit
# 0.4.6): fewer is a regression and fails the suite.
EXPECT = {"fuzzylite_agree": 61, "octave_agree": 37, "octave_demos_agree": 6}


def missing(what):
    if REQUIRE:
        print(f"peer_fuzzy: FAIL: {what} (HALFSTEP_REQUIRE_PEERS=1)")
        sys.exit(1)
    print(f"peer_fuzzy: skip: {what}")


def batch(exe, path, rows, dialect=None):
    """halfstep's outputs for rows (lists of floats); (outputs, None) or (None, error line)."""
    text = "\n".join(" ".join(repr(float(v)) for v in r) for r in rows) + "\n"
    cmd = [exe, "fis", "batch", path] + (["--dialect", dialect] if dialect else [])
    p = subprocess.run(cmd, input=text, capture_output=True, text=True)
    if p.returncode != 0:
        return None, (p.stderr.strip().splitlines() or ["(no message)"])[-1]
    out = [[float(t) for t in line.split()] for line in p.stdout.splitlines() if line.strip()]
    return out, None


def fll_counts(path):
    n_in = n_out = 0
    ranges = []
    cur = None
    for line in open(path):
        s = line.strip()
        if s.startswith("InputVariable:"):
            n_in += 1
            cur = "in"
        elif s.startswith("OutputVariable:"):
            n_out += 1
            cur = "out"
        elif s.startswith("RuleBlock:"):
            cur = None
        elif s.startswith("range:") and cur == "out":
            a, b = s.split()[1:3]
            ranges.append((float(a), float(b)))
    return n_in, n_out, ranges


def close(a, b, tol):
    if math.isnan(b):
        return math.isnan(a)
    if a == b:
        return True
    return not math.isnan(a) and abs(a - b) <= tol


def feature_error(msg):
    return any(w in msg for w in ("not supported", "unsupported"))


def fuzzylite_suite(exe, tmp, report):
    try:
        import fuzzylite
    except ImportError:
        missing("pyfuzzylite is not installed (pip install pyfuzzylite)")
        return []
    root = os.path.join(os.path.dirname(fuzzylite.__file__), "examples")
    pairs = sorted(p for p in glob.glob(f"{root}/**/*.fll", recursive=True)
                   if os.path.exists(p[:-4] + ".fld"))
    res = {"pairs": len(pairs), "agree": 0, "feature_error": 0, "fail": 0, "files": {}}
    exports = []
    for fll in pairs:
        name = os.path.relpath(fll, root)
        n_in, n_out, ranges = fll_counts(fll)
        lines = [l.split() for l in open(fll[:-4] + ".fld") if l.strip()]
        data = [[float(t) for t in l] for l in lines[1:]]
        rows = [r[:n_in] for r in data]
        out, err = batch(exe, fll, rows)
        if err is not None:
            kind = "feature_error" if feature_error(err) else "fail"
            res[kind] += 1
            res["files"][name] = f"{kind}: {err}"
            continue
        worst = 0.0
        bad = None
        for i, (r, y) in enumerate(zip(data, out)):
            for k in range(n_out):
                w = ranges[k][1] - ranges[k][0]
                tol = 1e-3 * (w if w > 0 else 1.0)
                want = r[n_in + k]
                if not close(y[k], want, tol):
                    bad = bad or f"row {i + 2} output {k + 1}: {y[k]} != {want}"
                elif not math.isnan(want):
                    worst = max(worst, abs(y[k] - want) / (w if w > 0 else 1.0))
        if bad or len(out) != len(data):
            res["fail"] += 1
            res["files"][name] = f"fail: {bad or 'row count'}"
        else:
            res["agree"] += 1
            res["files"][name] = f"agree (worst {worst:.1e} of range, {len(data)} rows)"
        fis = os.path.join(tmp, name.replace("/", "__")[:-4] + ".fis")
        p = subprocess.run([exe, "fis", "convert", fll, fis], capture_output=True, text=True)
        if p.returncode == 0:
            exports.append(("pyfuzzylite export " + name, fis))
        else:
            res["files"][name] += "; no .fis export: " + p.stderr.strip()
    res["exports"] = len(exports)
    report["fuzzylite"] = res
    print(f"fuzzylite: {res['pairs']} pairs: {res['agree']} agree to 1e-3 of the range, "
          f"{res['feature_error']} fail with a named-feature error, {res['fail']} fail; "
          f"{len(exports)} export to .fis")
    for k, v in res["files"].items():
        if not v.startswith("agree"):
            print(f"  {k}: {v}")
    return exports


def octave_demo_files():
    pats = ["/usr/share/octave/packages/fuzzy-logic-toolkit*/**/*.fis",
            os.path.expanduser("~/octave/fuzzy-logic-toolkit*/**/*.fis")]
    files = []
    for p in pats:
        files += glob.glob(p, recursive=True)
    return sorted(set(files))


def fis_ranges(path):
    """(input ranges, output ranges) of a .fis file, read plainly."""
    ins, outs, cur = [], [], None
    for line in open(path):
        s = line.strip()
        if s.startswith("[Input"):
            cur = ins
        elif s.startswith("[Output"):
            cur = outs
        elif s.startswith("[") :
            cur = None
        elif s.replace(" ", "").startswith("Range=") and cur is not None:
            inner = s.split("[", 1)[1].split("]", 1)[0].replace(",", " ").split()
            cur.append((float(inner[0]), float(inner[1])))
    return ins, outs


def octave_suite(exe, tmp, files, report):
    if shutil.which("octave") is None:
        missing("octave is not installed (apt-get install octave octave-fuzzy-logic-toolkit)")
        return
    rng = random.Random(14)
    jobs = []
    for label, path in files:
        ins, outs = fis_ranges(path)
        pts = [[rng.uniform(a, b) for (a, b) in ins] for _ in range(200)]
        k = len(jobs)
        pin = os.path.join(tmp, f"p{k}.txt")
        with open(pin, "w") as f:
            f.write("\n".join(" ".join(repr(v) for v in r) for r in pts) + "\n")
        jobs.append((label, path, pts, pin, os.path.join(tmp, f"o{k}.txt"), outs))
    script = ["pkg load fuzzy-logic-toolkit;"]
    for (_, path, _, pin, pout, _) in jobs:
        script.append(
            f"try, fis = readfis('{path}'); x = load('{pin}'); y = evalfis(x, fis); "
            f"save('-ascii', '-double', '{pout}', 'y'); "
            f"catch e, f = fopen('{pout}.err', 'w'); fprintf(f, '%s', e.message); fclose(f); end")
    m = os.path.join(tmp, "peer.m")
    open(m, "w").write("\n".join(script) + "\n")
    p = subprocess.run(["octave", "--no-gui", "--quiet", "--no-window-system", m],
                       capture_output=True, text=True)
    if "fuzzy-logic-toolkit" in p.stderr and "not" in p.stderr and not os.path.exists(jobs[0][4]) \
            and not os.path.exists(jobs[0][4] + ".err"):
        missing("Octave's fuzzy-logic-toolkit is not installed: " + p.stderr.strip()[:200])
        return
    res = {"files": {}, "agree": 0, "fail": 0, "octave_error": 0, "total": len(jobs)}
    for (label, path, pts, pin, pout, outs) in jobs:
        if os.path.exists(pout + ".err"):
            res["octave_error"] += 1
            res["files"][label] = "octave error: " + open(pout + ".err").read().strip()
            continue
        want = [[float(t) for t in l.split()] for l in open(pout) if l.strip()]
        got, err = batch(exe, path, pts, "octave")
        if err is not None:
            res["fail"] += 1
            res["files"][label] = "halfstep error: " + err
            continue
        bad, worst = None, 0.0
        for i, (a, b) in enumerate(zip(got, want)):
            for k, (lo, hi) in enumerate(outs):
                w = (hi - lo) if hi > lo else 1.0
                if not close(a[k], b[k], 1e-6 * w):
                    bad = bad or f"point {i + 1} {pts[i]} output {k + 1}: {a[k]} != {b[k]}"
                elif not math.isnan(b[k]):
                    worst = max(worst, abs(a[k] - b[k]) / w)
        if bad or len(got) != len(want):
            res["fail"] += 1
            res["files"][label] = "fail: " + (bad or "row count")
        else:
            res["agree"] += 1
            res["files"][label] = f"agree (worst {worst:.1e} of range)"
    report["octave"] = res
    print(f"octave: {res['total']} .fis files: {res['agree']} agree to 1e-6 of the range at 200 "
          f"points, {res['fail']} fail, {res['octave_error']} Octave cannot evaluate")
    for k, v in res["files"].items():
        print(f"  {k}: {v}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--halfstep", default="target/release/halfstep")
    ap.add_argument("--json")
    ap.add_argument("--no-octave", action="store_true")
    a = ap.parse_args()
    if not os.path.exists(a.halfstep):
        print(f"peer_fuzzy: FAIL: {a.halfstep} not built (cargo build --release)")
        return 1
    report = {}
    with tempfile.TemporaryDirectory() as tmp:
        exports = fuzzylite_suite(a.halfstep, tmp, report)
        if not a.no_octave:
            demos = [("octave demo " + os.path.basename(p), p) for p in octave_demo_files()]
            if not demos and shutil.which("octave"):
                missing("no demo .fis files of octave-fuzzy-logic-toolkit found")
            octave_suite(a.halfstep, tmp, demos + exports, report)
    if a.json:
        json.dump(report, open(a.json, "w"), indent=1)
    failed = report.get("fuzzylite", {}).get("fail", 0) + report.get("octave", {}).get("fail", 0)
    got = {
        "fuzzylite_agree": report.get("fuzzylite", {}).get("agree"),
        "octave_agree": report.get("octave", {}).get("agree"),
        "octave_demos_agree": sum(
            1 for k, v in report.get("octave", {}).get("files", {}).items()
            if k.startswith("octave demo") and v.startswith("agree")) if "octave" in report else None,
    }
    for k, want in EXPECT.items():
        if got[k] is not None and got[k] < want:
            print(f"peer_fuzzy: FAIL: {k} = {got[k]}, expected at least {want}")
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
