#!/usr/bin/env python3
"""A heat map of one metric over two swept parameters, from a sweep's JSONL output.

    halfstep sweep scenarios/paper-fuzzy.toml --param control.fuzzy.error_scale=0.25:2:8 \\
        --param control.fuzzy.output_scale=0.1:1.5:8 -o sweep.jsonl
    python examples/heatmap.py sweep.jsonl -o docs/figures/sweep_heatmap.png

The axes are the sweep's two parameters (or --x/--y when it has more: the other parameters'
lines are averaged per cell), the colour is --metric (default `perturbed_error_final_deg`, the
final perturbed-joint error in degrees) of --controller's lines (default: the only one there).
Cells whose runs lost balance are crossed out, those whose ZMP rings above --ringing-mm
(`zmp_ringing_mm`, default 0.1 mm: issue 11's target) circled; cells with no `ok` run are left
blank (grey).
Works on the output of `halfstep sweep`, `examples/ray_sweep.py` and merged Slurm shards alike.
"""

import argparse
import json
import sys
from collections import defaultdict

import numpy as np


def read_lines(path):
    """The sweep's lines as dicts."""
    with open(path) as f:
        return [json.loads(l) for l in f if l.strip()]


def grid(lines, x, y, metric, controller=None, ringing_mm=None):
    """(xs, ys, values, lost, rings): the sorted distinct values of parameters x and y, the mean
    of `metric` per cell over the `ok` lines of `controller` (NaN where none), shape (len(ys),
    len(xs)), and per cell whether any of its runs lost balance / had `zmp_ringing_mm` above
    `ringing_mm` (None: no cell rings)."""
    if controller is None:
        names = sorted({l["controller"] for l in lines})
        if len(names) != 1:
            raise ValueError(f"--controller: the sweep has {', '.join(names)}: name one")
        controller = names[0]
    lines = [l for l in lines if l["controller"] == controller]
    for p in (x, y):
        if not lines or p not in lines[0]["params"]:
            have = ", ".join(lines[0]["params"]) if lines else "no lines"
            raise ValueError(f"parameter `{p}` is not in the sweep (it has {have})")
    xs = sorted({l["params"][x] for l in lines})
    ys = sorted({l["params"][y] for l in lines})
    acc = defaultdict(list)
    lost = np.zeros((len(ys), len(xs)), dtype=bool)
    rings = np.zeros((len(ys), len(xs)), dtype=bool)
    for l in lines:
        i, j = ys.index(l["params"][y]), xs.index(l["params"][x])
        if l.get("status") == "ok" and l.get(metric) is not None:
            acc[i, j].append(float(l[metric]))
        if not l.get("balance_kept", False):
            lost[i, j] = True
        r = l.get("zmp_ringing_mm")
        if ringing_mm is not None and r is not None and r > ringing_mm:
            rings[i, j] = True
    values = np.full((len(ys), len(xs)), np.nan)
    for (i, j), v in acc.items():
        values[i, j] = float(np.mean(v))
    return xs, ys, values, lost, rings


def plot(xs, ys, values, lost, rings, x, y, metric, title, out):
    """Draws the heat map into `out` (PNG or SVG by extension)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=120)
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="#bbbbbb")
    im = ax.imshow(np.ma.masked_invalid(values), origin="lower", cmap=cmap, aspect="auto")
    ax.set_xticks(range(len(xs)), [f"{v:.3g}" for v in xs])
    ax.set_yticks(range(len(ys)), [f"{v:.3g}" for v in ys])
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    for i, j in zip(*np.nonzero(lost)):
        ax.text(j, i, "×", ha="center", va="center", color="white", fontsize=12)
    for i, j in zip(*np.nonzero(rings)):
        ax.plot(j, i + 0.18, "o", mfc="none", mec="white", ms=6)
    for i in range(len(ys)):
        for j in range(len(xs)):
            if np.isfinite(values[i, j]) and len(xs) * len(ys) <= 100:
                ax.text(j, i - 0.28, f"{values[i, j]:.1f}", ha="center", va="center",
                        color="white", fontsize=6)
    fig.colorbar(im, ax=ax, label=metric)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("sweep", help="a sweep's JSONL output")
    p.add_argument("--x", help="parameter on the horizontal axis (default: the sweep's second)")
    p.add_argument("--y", help="parameter on the vertical axis (default: the sweep's first)")
    p.add_argument("--metric", default="perturbed_error_final_deg")
    p.add_argument("--controller")
    p.add_argument("--ringing-mm", type=float, default=0.1,
                   help="circle the cells whose zmp_ringing_mm exceeds this (issue 11's target: 0.1)")
    p.add_argument("-o", "--output", required=True, help="PNG or SVG file")
    a = p.parse_args(argv)
    lines = read_lines(a.sweep)
    if not lines:
        sys.exit(f"heatmap: {a.sweep} has no lines")
    params = list(lines[0]["params"])
    if (a.x is None or a.y is None) and len(params) < 2:
        sys.exit(f"heatmap: the sweep has {len(params)} parameter(s); a heat map needs two")
    x = a.x or params[1]
    y = a.y or params[0]
    try:
        xs, ys, values, lost, rings = grid(lines, x, y, a.metric, a.controller, a.ringing_mm)
    except ValueError as e:
        sys.exit(f"heatmap: {e}")
    ctl = a.controller or lines[0]["controller"]
    title = (f"{a.metric} of {lines[0]['scenario']} ({ctl})\n"
             f"× lost balance, ○ ZMP ringing > {a.ringing_mm:g} mm")
    plot(xs, ys, values, lost, rings, x, y, a.metric, title, a.output)
    print(f"heatmap: {len(ys)}×{len(xs)} cells from {len(lines)} lines -> {a.output}")


if __name__ == "__main__":
    main()
