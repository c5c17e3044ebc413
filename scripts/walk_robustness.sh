#!/usr/bin/env bash
# Issue 19: how robust capture_step's recovery is to its swing-leg PD. On the walk scenario
# (scenarios/walk-pid.toml, 4 half-steps) and the four outward cases (patterns - + - + and
# - - + + of joints 9, 15, 16, 22 at 3 and 5 deg), a 3 x 3 x 3 grid around the defaults of
# walk.capture_step.swing_kp (V/rad), swing_kd (V s/rad) and swing_max_v (V); prints per grid
# point which cases recover within two steps (recovered_at_step <= 2), and per case the count.
# Usage: scripts/walk_robustness.sh [path/to/halfstep]   (108 runs, about 30 s on 2 cores)
set -euo pipefail
BIN="${1:-target/release/halfstep}"
OUT="$(mktemp -d)"
CASES=("3 -1 1 -1 1" "3 -1 -1 1 1" "5 -1 1 -1 1" "5 -1 -1 1 1")
for k in 0 1 2 3; do
  read -r amp a b c d <<< "${CASES[$k]}"
  "$BIN" sweep scenarios/walk-pid.toml -o "$OUT/$k.jsonl" --controllers capture_step \
    --param "walk.capture_step.swing_kp=1000,1500,2000" \
    --param "walk.capture_step.swing_kd=20,30,40" \
    --param "walk.capture_step.swing_max_v=8,12,16" \
    --param "perturbation.offsets_deg.9=$((a * amp))" --param "perturbation.offsets_deg.15=$((b * amp))" \
    --param "perturbation.offsets_deg.16=$((c * amp))" --param "perturbation.offsets_deg.22=$((d * amp))" \
    >/dev/null
done
python3 - "$OUT" <<'PY'
import glob, json, sys
rows = [json.loads(l) for f in sorted(glob.glob(sys.argv[1] + "/*.jsonl")) for l in open(f)]
def case(p):
    a, b, c, d = (p[f"perturbation.offsets_deg.{j}"] for j in (9, 15, 16, 22))
    sg = tuple(int(x / abs(x)) for x in (a, b, c, d))
    return {(-1, 1, -1, 1): f"{abs(a):g} deg - + - +", (-1, -1, 1, 1): f"{abs(a):g} deg - - + +"}[sg]
grid, count = {}, {}
for r in rows:
    c = case(r["params"])
    m = r.get("metrics", r)
    key = tuple(r["params"][f"walk.capture_step.{k}"] for k in ("swing_kp", "swing_kd", "swing_max_v"))
    ok = m.get("recovered_at_step") is not None and m["recovered_at_step"] <= 2
    grid.setdefault(key, {})[c] = ok
    count[c] = count.get(c, 0) + ok
cases = sorted(count)
print("| swing_kp, swing_kd, swing_max_v | " + " | ".join(cases) + " |")
print("|---|" + "---|" * len(cases))
for key in sorted(grid):
    print(f"| {key[0]:g}, {key[1]:g}, {key[2]:g} | " + " | ".join("recovered" if grid[key].get(c) else "-" for c in cases) + " |")
print(f"| recovered within 2 steps, of {len(grid)} | " + " | ".join(str(count[c]) for c in cases) + " |")
PY
