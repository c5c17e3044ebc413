#!/usr/bin/env python3
"""Tune the fuzzy regulator (scales, membership-function widths, k_fuzzy) and Table 1's cells
with Optuna, trials in parallel on Python threads, and write the best scenario as TOML.

    python examples/tune_fuzzy.py [SCENARIO] [--trials 200] [--seed 0] [--jobs N] \\
        [--controller fuzzy|pid] -o tuned.toml
    halfstep run tuned.toml          # the file is a scenario like any other (the workbench opens it)

The objective (smaller is better), from the metrics dict of one perturbed run (the keys of
`halfstep run --json`):

    J = perturbed_error_final_deg                    final error of the perturbed joints, deg
      + EFFORT_WEIGHT * effort                       corrective effort sum(du^2 dt)
      + LOST_BALANCE_PENALTY   if not balance_kept
      + CAPTURE_PENALTY        if capture_point_left_region_s is not None
                               (the capture point left the region the step reaches)
      + RINGING_PENALTY        if zmp_ringing_mm > RINGING_LIMIT_MM

The capture-point penalty is a constant: on the shipped scenario every controller loses the
capture point at ~0.05 s (README, "headline finding"), so it ranks nothing there but keeps J
honest for scenarios where some trials keep it. The ringing term is not in the issue's
objective; it guards the known trap of this loop (ARCHITECTURE.md: stronger local gains ring;
issue 11's target is < 0.1 mm), without it the tuner buys error with a ringing ZMP.

Search space (controller fuzzy): control.fuzzy.error_scale, error_change_scale, output_scale;
one width (sigma of the gaussmf sets) per fuzzy variable, as a factor on the shipped widths
(the system is copied inline, so the widths are scenario paths:
control.fuzzy.inline.inputs.0.mfs.K.params.0, ...); k_fuzzy's max and inc; Table 1's Max cells
(control.zmp_pid.kp.0/1/2.max, kd.0.max). With --controller pid: Table 1's and Table 2's cells
(control.local_pid.kp.0.max/inc/dec, kd.0.max/inc) instead of the fuzzy ones.

Trials run on --jobs threads (default: all cores): the halfstep package releases the GIL while
the core runs, and one ReferenceCache solves the reference once for every trial (only control
changes). The first trial is the starting scenario itself. With more than one job the order in
which trials finish varies, so the sampler's seed fixes the draws but not the exact result.
"""

import argparse
import json
import math
import os
import sys
import time

import optuna

import halfstep as hs

EFFORT_WEIGHT = 1.0
LOST_BALANCE_PENALTY = 1000.0
CAPTURE_PENALTY = 100.0
RINGING_LIMIT_MM = 0.1
RINGING_PENALTY = 100.0

FUZZY_VARS = [("inputs", 0), ("inputs", 1), ("outputs", 0)]


def objective_of(m):
    """J of one run's metrics dict (see the module's doc)."""
    j = m["perturbed_error_final_deg"] + EFFORT_WEIGHT * m["effort"]
    if not m["balance_kept"]:
        j += LOST_BALANCE_PENALTY
    if m["capture_point_left_region_s"] is not None:
        j += CAPTURE_PENALTY
    if not (m["zmp_ringing_mm"] <= RINGING_LIMIT_MM):  # NaN counts as ringing
        j += RINGING_PENALTY
    if not math.isfinite(j):
        j = 10 * LOST_BALANCE_PENALTY
    return j


def mf_width_paths(sc, kind, k):
    """The sigma paths of the gaussmf sets of one fuzzy variable, with their shipped values."""
    out = []
    m = 0
    while True:
        base = f"control.fuzzy.inline.{kind}.{k}.mfs.{m}"
        try:
            shape = sc.get(base + ".kind")
        except ValueError:
            return out
        if shape == "gaussmf":
            out.append((base + ".params.0", sc.get(base + ".params.0")))
        m += 1


def search_space(sc, controller):
    """[(name, low, high, log)] of the trial's parameters, and a function that sets a trial's
    values on a copy of `sc`. Names are scenario paths, or `width:<kind>.<k>` for a factor on
    the widths of one fuzzy variable."""
    space = [
        ("control.zmp_pid.kp.0.max", 0.0, 0.15, False),
        ("control.zmp_pid.kp.1.max", 0.0, 0.15, False),
        ("control.zmp_pid.kp.2.max", 0.0, 2.0, False),
        ("control.zmp_pid.kd.0.max", 0.0, 5.0, False),
    ]
    widths = {}
    if controller == "fuzzy":
        space += [
            ("control.fuzzy.error_scale", 0.25, 4.0, True),
            ("control.fuzzy.error_change_scale", 1.0, 40.0, True),
            ("control.fuzzy.output_scale", 0.1, 2.0, True),
            ("control.fuzzy.k_fuzzy.max", 0.2, 1.0, False),
            ("control.fuzzy.k_fuzzy.inc", 0.001, 0.05, True),
        ]
        for kind, k in FUZZY_VARS:
            name = f"width:{kind}.{k}"
            widths[name] = mf_width_paths(sc, kind, k)
            space.append((name, 0.5, 2.0, True))
    else:
        space += [
            ("control.local_pid.kp.0.max", 0.5, 200.0, True),
            ("control.local_pid.kp.0.inc", 0.001, 0.1, True),
            ("control.local_pid.kp.0.dec", 0.001, 0.1, True),
            ("control.local_pid.kd.0.max", 0.0, 5.0, False),
            ("control.local_pid.kd.0.inc", 0.0001, 0.01, True),
        ]

    def apply(values):
        vals = {}
        for name, v in values.items():
            if name.startswith("width:"):
                for path, sigma in widths[name]:
                    vals[path] = sigma * v
            else:
                vals[name] = v
        return sc.with_values(vals)

    return space, apply


def start_values(sc, space):
    """The starting scenario's values of the search space (width factors: 1), clipped into it."""
    out = {}
    for name, lo, hi, _log in space:
        v = 1.0 if name.startswith("width:") else float(sc.get(name))
        out[name] = min(max(v, lo), hi)
    return out


def tune(sc, controller="fuzzy", trials=200, seed=0, jobs=None):
    """Runs the study; returns (study, start objective, best scenario, best metrics)."""
    sc = sc.copy()
    if controller == "fuzzy":
        sc.inline_fuzzy()
    space, apply = search_space(sc, controller)
    cache = hs.ReferenceCache()
    start_m = hs.run(sc, controller, cache=cache).metrics
    start_j = objective_of(start_m)

    def objective(trial):
        values = {n: trial.suggest_float(n, lo, hi, log=log) for n, lo, hi, log in space}
        try:
            cand = apply(values)
        except ValueError as e:  # a combination the scenario refuses (e.g. min above max)
            trial.set_user_attr("refused", str(e))
            return 10 * LOST_BALANCE_PENALTY
        m = hs.run(cand, controller, cache=cache).metrics
        for k in ("perturbed_error_final_deg", "effort", "zmp_ringing_mm", "balance_kept"):
            trial.set_user_attr(k, m[k])
        return objective_of(m)

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(seed=seed))
    study.enqueue_trial(start_values(sc, space))
    study.optimize(objective, n_trials=trials, n_jobs=jobs or os.cpu_count() or 1)
    best = apply(study.best_params)
    best_m = hs.run(best, controller, cache=cache).metrics
    return study, start_j, best, best_m


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scenario", nargs="?", help="scenario file (default: the built-in paper-fuzzy)")
    p.add_argument("--controller", choices=["fuzzy", "pid"], default="fuzzy")
    p.add_argument("--trials", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--jobs", type=int, help="parallel trials (threads; default: all cores)")
    p.add_argument("-o", "--output", required=True, help="the best scenario, TOML")
    p.add_argument("--json", action="store_true", help="print one JSON summary line")
    a = p.parse_args(argv)
    try:
        sc = hs.Scenario.load(a.scenario) if a.scenario else hs.Scenario.builtin("paper-fuzzy")
    except ValueError as e:
        sys.exit(f"tune_fuzzy: {e}")
    t0 = time.perf_counter()
    study, start_j, best, best_m = tune(sc, a.controller, a.trials, a.seed, a.jobs)
    elapsed = time.perf_counter() - t0
    best.save(a.output)
    summary = {
        "trials": len(study.trials), "seconds": elapsed, "start_objective": start_j,
        "best_objective": study.best_value, "best_objective_rerun": objective_of(best_m),
        "best_params": study.best_params, "best_metrics": best_m, "output": a.output,
    }
    if a.json:
        print(json.dumps(summary))
    else:
        print(f"tune_fuzzy: {len(study.trials)} trials in {elapsed:.1f} s; objective {start_j:.3f} "
              f"(start) -> {study.best_value:.3f} (best): perturbed error "
              f"{best_m['perturbed_error_final_deg']:.2f} deg, effort {best_m['effort']:.2f}, "
              f"ringing {best_m['zmp_ringing_mm']:.3f} mm, {best_m['outcome']}")
        for k, v in study.best_params.items():
            print(f"  {k} = {v:.6g}")
        print(f"best scenario -> {a.output}")


if __name__ == "__main__":
    main()
