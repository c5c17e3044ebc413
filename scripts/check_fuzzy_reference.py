#!/usr/bin/env python3
"""Compare halfstep's fuzzy engine with pyfuzzylite and scikit-fuzzy (not a shipped test).

Usage: python scripts/check_fuzzy_reference.py [path/to/halfstep]   (default: the release build)
Needs numpy, pyfuzzylite (7.x) and scikit-fuzzy (with scipy, packaging, networkx). Exits 1 when
halfstep and the skfuzzy-built sets with MATLAB's defuzzification differ by more than 1e-12 on
any system (there the definitions agree); the other columns are reported, not judged. FAST=1
skips the 4000-point fuzzylite column (pure Python, about 3 of the 4 minutes; CI runs that).

halfstep is run as a black box: `fis surface --n N --csv` for its outputs on an N x N
grid over the first two inputs, and `fis convert` to produce the .fll pyfuzzylite reads.

Discretisation:
- halfstep (MATLAB evalfis): `resolution` points on [lo, hi], both ends included.
- fuzzylite: midpoint rule, `resolution` intervals, samples lo + (i + 1/2) dx.
  "same grid" runs widen fuzzylite's output range by half a step on each side so its
  samples fall exactly on MATLAB's grid; "native" runs use fuzzylite's own grid.
  fuzzylite's Bisector is a two-sided sweep (not MATLAB's first cumulative point) and its
  SmallestOfMaximum/LargestOfMaximum take min/max x (MATLAB: min/max |x|); the som/lom
  systems below have positive output ranges, where the definitions agree. fuzzylite's
  MeanOfMaximum is the midpoint of the smallest and largest maximising x, not MATLAB's
  mean of all of them (they differ when the maximum sits on two separate plateaus), and
  fuzzylite by default skips rules whose activation is below 1e-5 (set to 0 here).
  Last measured (21 x 21 points, resolution 101): same grid <= 2.6e-15 for centroid and
  som; bisector 1.6e-2 (algorithm), mom 3.07 (definition), lom 0.1 = one grid step (a
  tie broken by fuzzylite's grid rounding); skfuzzy sets + MATLAB defuzz <= 1.3e-15 on
  every system.
- "skf+MATLAB": the skfuzzy-built sets on MATLAB's grid, defuzzified by a numpy
  re-writing of MATLAB's defuzz.m (sampled sums; som/lom by |x|): should agree to rounding.
- scikit-fuzzy: the same 101-point grid for the sets (skfuzzy membership functions, rule
  logic written here in numpy), but `defuzz` integrates the piecewise-linear set
  (centroid/bisector of the polygon), so it differs from the sampled sums by O(h^2)/O(h).
"""

import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "halfstep")

# Where the definitions agree (skfuzzy's sets, MATLAB's defuzzification) halfstep must match to
# round-off: the script exits 1 above this (measured 1.2e-15).
TOL_MATLAB = 1e-12

import fuzzylite as fl  # noqa: E402

# fuzzylite skips rules whose activation is within abs_tolerance (1e-5) of 0, and compares
# maxima with that tolerance; MATLAB (and halfstep) compare exactly.
fl.lib.abs_tolerance = 0.0
import skfuzzy as skf  # noqa: E402

# ---------------------------------------------------------------- systems (as .fis text)


def fis_text(sys_):
    out = ["[System]", f"Name='{sys_['name']}'", "Type='mamdani'", "Version=2.0",
           f"NumInputs={len(sys_['inputs'])}", f"NumOutputs={len(sys_['outputs'])}",
           f"NumRules={len(sys_['rules'])}"]
    for k in ("AndMethod", "OrMethod", "ImpMethod", "AggMethod", "DefuzzMethod"):
        out.append(f"{k}='{sys_[k]}'")
    for sect, vs in (("Input", sys_["inputs"]), ("Output", sys_["outputs"])):
        for i, (name, lo, hi, mfs) in enumerate(vs):
            out += ["", f"[{sect}{i + 1}]", f"Name='{name}'", f"Range=[{lo} {hi}]", f"NumMFs={len(mfs)}"]
            for k, (mname, kind, params) in enumerate(mfs):
                out.append(f"MF{k + 1}='{mname}':'{kind}',[{' '.join(repr(p) for p in params)}]")
    out += ["", "[Rules]"]
    for ante, cons, w, conn in sys_["rules"]:
        out.append(f"{' '.join(map(str, ante))}, {' '.join(map(str, cons))} ({w}) : {conn}")
    return "\n".join(out) + "\n"


IN_MIXED = [
    ("a", -1.0, 1.0, [("L", "trapmf", [-1.5, -1.0, -0.6, 0.0]),
                      ("M", "gbellmf", [0.4, 2.0, 0.0]),
                      ("H", "sigmf", [8.0, 0.4])]),
    ("b", 0.0, 10.0, [("lo", "trimf", [0.0, 0.0, 6.0]),
                      ("mid", "gauss2mf", [1.0, 4.0, 1.5, 6.0]),
                      ("hi", "gaussmf", [2.0, 10.0])]),
]
RULES_MIXED = [
    ([1, 1], [1], 1, 1), ([1, 2], [2], 0.7, 1), ([2, 0], [2], 1, 1), ([3, 3], [3], 1, 2),
    ([-2, 3], [3], 0.5, 1), ([2, -1], [1], 1, 2), ([3, 1], [2], 1, 1), ([0, 2], [3], 0.3, 1),
]


def mixed(name, and_, or_, imp, agg, dfz, out_range, out_mfs):
    return dict(name=name, AndMethod=and_, OrMethod=or_, ImpMethod=imp, AggMethod=agg,
                DefuzzMethod=dfz, inputs=IN_MIXED,
                outputs=[("y", out_range[0], out_range[1], out_mfs)], rules=RULES_MIXED)


OUT_SMOOTH = [("n", "gaussmf", [0.3, -1.0]), ("z", "trimf", [-0.6, 0.0, 0.5]),
              ("p", "gbellmf", [0.4, 1.5, 0.9])]
OUT_PLATEAU = [("n", "trapmf", [0.0, 1.0, 3.0, 5.0]), ("z", "trapmf", [3.0, 4.5, 6.0, 7.0]),
               ("p", "trapmf", [6.0, 8.0, 9.5, 10.0])]

SYSTEMS = [
    ("paper default", None),
    ("prod/probor/prod/sum centroid", mixed("ps", "prod", "probor", "prod", "sum", "centroid", (-1.5, 1.5), OUT_SMOOTH)),
    ("min/max/min/max centroid", mixed("mm", "min", "max", "min", "max", "centroid", (-1.5, 1.5), OUT_SMOOTH)),
    ("prod/max/min/probor bisector", mixed("bi", "prod", "max", "min", "probor", "bisector", (-1.5, 1.5), OUT_SMOOTH)),
    ("min/max/min/max mom", mixed("mo", "min", "max", "min", "max", "mom", (0.0, 10.0), OUT_PLATEAU)),
    ("min/max/min/max som", mixed("so", "min", "max", "min", "max", "som", (0.0, 10.0), OUT_PLATEAU)),
    ("min/max/min/max lom", mixed("lo", "min", "max", "min", "max", "lom", (0.0, 10.0), OUT_PLATEAU)),
]

# ---------------------------------------------------------------- halfstep (black box)


def run(*args):
    r = subprocess.run([BIN, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"halfstep {' '.join(args)} failed: {r.stderr}")
    return r.stdout


def halfstep_surface(path, n, tmp):
    csv = os.path.join(tmp, "s.csv")
    run("fis", "surface", path, "--n", str(n), "--csv", csv)
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1], data[:, 2]


def with_resolution(fis_path, res, tmp):
    text = open(fis_path).read().replace("DefuzzMethod=", f"NumSamplePoints={res}\nDefuzzMethod=", 1)
    p = os.path.join(tmp, f"r{res}.fis")
    open(p, "w").write(text)
    return p

# ---------------------------------------------------------------- pyfuzzylite


def fuzzylite_eval(fll_path, xs, ys, same_grid, resolution):
    eng = fl.FllImporter().from_string(open(fll_path).read())
    out = eng.output_variables[0]
    lo, hi = out.minimum, out.maximum
    if same_grid:
        h = (hi - lo) / (resolution - 1)
        out.minimum, out.maximum = lo - h / 2, hi + h / 2
    out.defuzzifier.resolution = resolution
    a, b = eng.input_variables[0], eng.input_variables[1]
    res = []
    for x, y in zip(xs, ys):
        a.value, b.value = x, y
        eng.process()
        res.append(out.value)
    return np.array(res)

# ---------------------------------------------------------------- scikit-fuzzy


def skf_mf(kind, p, x):
    if kind == "gaussmf":
        return skf.gaussmf(x, p[1], p[0])
    if kind == "gauss2mf":
        return skf.gauss2mf(x, p[1], p[0], p[3], p[2])
    if kind == "trimf":
        return skf.trimf(x, p)
    if kind == "trapmf":
        return skf.trapmf(x, p)
    if kind == "gbellmf":
        return skf.gbellmf(x, p[0], p[1], p[2])
    if kind == "sigmf":
        return skf.sigmf(x, p[1], p[0])
    raise ValueError(kind)


def matlab_defuzz(x, mf, mode):
    """MATLAB defuzz.m on sampled sets, re-written here from its documentation."""
    if mode == "centroid":
        return float((x * mf).sum() / mf.sum())
    if mode == "bisector":
        c = np.cumsum(mf)
        return float(x[np.argmax(c >= c[-1] / 2)])
    at = x[mf == mf.max()]
    if mode == "mom":
        return float(at.mean())
    if mode == "som":
        return float(at[np.argmin(np.abs(at))])
    return float(at[np.argmax(np.abs(at))])


def skfuzzy_eval(s, xs, ys, n=101, defuzz=None):
    name, lo, hi, omfs = s["outputs"][0]
    # MATLAB's linspace rounding, lo + k (hi - lo) / (n - 1) (numpy's lo + k step can break
    # exact ties between a clipped plateau and a set's flank differently)
    grid = lo + np.arange(n) * (hi - lo) / (n - 1)
    grid[-1] = hi
    otab = [skf_mf(k, p, grid) for _, k, p in omfs]
    res = []
    for x, y in zip(xs, ys):
        vals = []
        for (vname, vlo, vhi, mfs), v in zip(s["inputs"], (x, y)):
            v = min(max(v, vlo), vhi)
            vals.append([float(skf_mf(k, p, np.array([v]))[0]) for _, k, p in mfs])
        agg = np.zeros(n)
        for ante, cons, w, conn in s["rules"]:
            terms = []
            for i, a in enumerate(ante):
                if a != 0:
                    m = vals[i][abs(a) - 1]
                    terms.append(1 - m if a < 0 else m)
            if conn == 1:
                st = 1.0
                for t in terms:
                    st = min(st, t) if s["AndMethod"] == "min" else st * t
            else:
                st = 0.0
                for t in terms:
                    st = max(st, t) if s["OrMethod"] == "max" else st + t - st * t
            st *= w
            c = cons[0]
            if c == 0 or st <= 0:
                continue
            tab = otab[abs(c) - 1] if c > 0 else 1 - otab[abs(c) - 1]
            imp = np.minimum(st, tab) if s["ImpMethod"] == "min" else st * tab
            if s["AggMethod"] == "max":
                agg = np.maximum(agg, imp)
            elif s["AggMethod"] == "sum":
                agg = agg + imp
            else:
                agg = agg + imp - agg * imp
        if agg.sum() == 0:
            res.append((lo + hi) / 2)
        else:
            res.append((defuzz or skf.defuzz)(grid, agg, s["DefuzzMethod"]))
    return np.array(res)


def paper_as_dict(path):
    """Parse the shipped .fis minimally for the skfuzzy re-implementation."""
    inputs, outputs, rules, cur, sysd = [], [], [], None, {}
    for line in open(path):
        line = line.strip()
        if not line or line == "[System]":
            continue
        if line.startswith("[Input") or line.startswith("[Output"):
            cur = ["", 0, 0, []]
            (inputs if line.startswith("[Input") else outputs).append(cur)
        elif line == "[Rules]":
            cur = "rules"
        elif cur == "rules":
            left, conn = line.rsplit(":", 1)
            left, w = left.split("(")
            a, c = left.split(",")
            rules.append(([int(t) for t in a.split()], [int(t) for t in c.split()],
                          float(w.strip(" )")), int(conn)))
        elif cur is None:
            k, v = line.split("=", 1)
            sysd[k] = v.strip("'")
        else:
            k, v = line.split("=", 1)
            if k == "Name":
                cur[0] = v.strip("'")
            elif k == "Range":
                cur[1], cur[2] = map(float, v.strip("[]").split())
            elif k.startswith("MF"):
                nm, rest = v.split(":", 1)
                kind, ps = rest.split(",", 1)
                cur[3].append((nm.strip("'"), kind.strip("'"), [float(t) for t in ps.strip("[]").split()]))
    sysd.update(inputs=[tuple(i) for i in inputs], outputs=[tuple(o) for o in outputs], rules=rules)
    return sysd

# ---------------------------------------------------------------- main


def main():
    n = 21  # 21 x 21 = 441 input points per system
    worst = {}
    with tempfile.TemporaryDirectory() as tmp:
        print(f"halfstep: {BIN}; fuzzylite {fl.__version__}; scikit-fuzzy {skf.__version__}")
        print(f"{n}x{n} input points per system; output resolution 101 unless noted\n")
        hdr = f"{'system':34s} {'fl same grid':>13s} {'fl native 101':>14s} {'fl/hs 4000':>11s} {'skfuzzy':>10s} {'skf+MATLAB':>10s}"
        print(hdr)
        for label, s in SYSTEMS:
            if s is None:
                fis_path = os.path.join(ROOT, "assets", "paper-regulator.fis")
                sd = paper_as_dict(fis_path)
            else:
                fis_path = os.path.join(tmp, s["name"] + ".fis")
                open(fis_path, "w").write(fis_text(s))
                sd = s
            fll_path = os.path.join(tmp, "x.fll")
            run("fis", "convert", fis_path, fll_path)
            xs, ys, hs = halfstep_surface(fis_path, n, tmp)
            same = np.max(np.abs(fuzzylite_eval(fll_path, xs, ys, True, 101) - hs))
            native = np.max(np.abs(fuzzylite_eval(fll_path, xs, ys, False, 101) - hs))
            # both at high resolution: discretisation error vanishes
            # (fuzzylite is pure Python: a 9 x 9 grid there; FAST=1 skips it)
            if os.environ.get("FAST"):
                hi = float("nan")
            else:
                hp = with_resolution(fis_path, 4001, tmp)
                xs9, ys9, hs_hi = halfstep_surface(hp, 9, tmp)
                hi = np.max(np.abs(fuzzylite_eval(fll_path, xs9, ys9, False, 4000) - hs_hi))
            sk = np.max(np.abs(skfuzzy_eval(sd, xs, ys) - hs))
            skm = np.max(np.abs(skfuzzy_eval(sd, xs, ys, defuzz=matlab_defuzz) - hs))
            span = sd["outputs"][0][2] - sd["outputs"][0][1]
            print(f"{label:34s} {same:13.3e} {native:14.3e} {hi:11.3e} {sk:10.3e} {skm:10.3e}   (output span {span:g})")
            worst[label] = (same, native, hi, sk, skm)
    w_same = max(v[0] for k, v in worst.items() if "bisector" not in k)
    print(f"\nlargest |difference| vs fuzzylite on the same grid (excluding bisector): {w_same:.3e}")
    print(f"largest |difference| vs skfuzzy sets + MATLAB defuzz (all systems): {max(v[4] for v in worst.values()):.3e}")
    print(f"bisector vs fuzzylite (different algorithm): {worst['prod/max/min/probor bisector'][0]:.3e}")
    skm = max(v[4] for v in worst.values())
    if skm > TOL_MATLAB:
        sys.exit(f"FAIL: halfstep and the skfuzzy sets + MATLAB defuzz differ by {skm:.3e} > {TOL_MATLAB:g}")


if __name__ == "__main__":
    main()
