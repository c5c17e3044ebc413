#!/usr/bin/env bash
# The double-support walk table of the guide's findings page (issue 19): the five controllers on
# scenarios/walk-ds-pid.toml (a 0.1 s double support after each heel strike), 8 half-steps, the
# unperturbed walk and the four sign patterns of (9, 15, 16, 22) at 3 and 5 deg. Usage:
# scripts/walk_ds_findings.sh [BINARY]  (default target/release/halfstep; N=steps, SC=scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${1:-target/release/halfstep}"
N=${N:-8}; SC=${SC:-scenarios/walk-ds-pid.toml}
PATTERNS=("1 -1 1 -1" "-1 1 -1 1" "1 1 -1 -1" "-1 -1 1 1")
NAMES=("+ - + - (paper)" "- + - +" "+ + - -" "- - + +")
echo "| amplitude, pattern | baseline | zmp_only | pid | fuzzy | capture_step |"
echo "|---|---|---|---|---|---|"
for amp in 0 3 5; do for k in 0 1 2 3; do
  [ $amp = 0 ] && [ $k != 0 ] && continue
  read -r a b c d <<< "${PATTERNS[$k]}"
  out=$(mktemp -u).jsonl
  "$BIN" sweep $SC -o $out --controllers baseline,zmp_only,pid,fuzzy,capture_step --param timing.steps=$N \
    --param "perturbation.offsets_deg.9=$(python3 -c "print($a*$amp)")" --param "perturbation.offsets_deg.15=$(python3 -c "print($b*$amp)")" \
    --param "perturbation.offsets_deg.16=$(python3 -c "print($c*$amp)")" --param "perturbation.offsets_deg.22=$(python3 -c "print($d*$amp)")" >/dev/null 2>&1
  python3 - $out "$amp" "${NAMES[$k]}" <<'PY'
import json,sys
rows={json.loads(l)["controller"]: json.loads(l) for l in open(sys.argv[1])}
cells=[]
for c in ["baseline","zmp_only","pid","fuzzy","capture_step"]:
    m=rows[c].get("metrics",rows[c])
    held=[x for x in (m.get("double_support_s") or [])[1:] if x is not None]
    full=sum(1 for x in held if x >= 0.0995)
    ds=f"; DS {full}/{len(held)} full" if held or m.get("double_support_note") else ""
    if m.get("fell"):
        cells.append(f"fell {m['fall_s']:.2f} s (step {m['fall_step']}){ds}")
    else:
        import re
        o=m.get("outcome") or rows[c].get("outcome") or ""
        if "diverged" in o:
            t=re.search(r"diverged at t = ([0-9.]+)", o).group(1)
            cells.append(f"diverged at {float(t):.2f} s{ds}")
        elif "ended with the swing foot" in o:
            g=re.search(r"step (\d+) ended with the swing foot (\d+) mm", o)
            cells.append(f"stopped in step {g.group(1)} (swing foot {g.group(2)} mm up at its end){ds}")
        else:
            cells.append(f"{m['steps_completed']} of 8{ds}")
print(f"| {sys.argv[2]}°, {sys.argv[3]} | " + " | ".join(cells) + " |")
PY
  rm -f "$out"
done; done
