#!/usr/bin/env bash
# Issue 19's findings: the walk scenario (scenarios/walk-pid.toml, 4 half-steps) under the four
# lateral/medial sign patterns of joints (9, 15, 16, 22) at 0, 3 and 5 deg, for the five
# controllers. Writes one JSON line per run (halfstep sweep) and prints the table of the README.
# Usage: scripts/walk_findings.sh [path/to/halfstep] [OUT.jsonl]
#   KXI=2 scripts/walk_findings.sh ...   the same with capture_step's ξ feedback on the ZMP at k_xi = 2
#                                        (walk.capture_step.k_xi; the default 0 is off)
#   PARAMS="walk.capture_step.zmp_offset=false ..." scripts/walk_findings.sh ...
#                                        any other scenario paths set for every run
#   SCENARIO=scenarios/talos-walk-pid.toml JOINTS="leg_right_6_joint leg_right_2_joint leg_left_2_joint leg_left_6_joint" \
#     scripts/walk_findings.sh ...       another walk (a robot's: its URDF on ROS_PACKAGE_PATH) and
#                                        the keys of its four pattern joints (the paper's 9 15 16 22)
set -euo pipefail
SCENARIO="${SCENARIO:-scenarios/walk-pid.toml}"
read -r J1 J2 J3 J4 <<< "${JOINTS:-9 15 16 22}"
BIN="${1:-target/release/halfstep}"
OUT="${2:-$(mktemp -d)/walk_findings.jsonl}"
rm -f "$OUT"
PATTERNS=("1 -1 1 -1" "-1 1 -1 1" "1 1 -1 -1" "-1 -1 1 1")
for amp in 0 3 5; do
  for k in 0 1 2 3; do
    read -r a b c d <<< "${PATTERNS[$k]}"
    part="$(mktemp -u).jsonl"
    extra=()
    if [ -n "${KXI:-}" ]; then extra=(--param "walk.capture_step.k_xi=$KXI"); fi
    for p in ${PARAMS:-}; do extra+=(--param "$p"); done
    "$BIN" sweep "$SCENARIO" -o "$part" "${extra[@]}" \
      --controllers baseline,zmp_only,pid,fuzzy,capture_step \
      --param "perturbation.offsets_deg.$J1=$(python3 -c "print($a*$amp)")" \
      --param "perturbation.offsets_deg.$J2=$(python3 -c "print($b*$amp)")" \
      --param "perturbation.offsets_deg.$J3=$(python3 -c "print($c*$amp)")" \
      --param "perturbation.offsets_deg.$J4=$(python3 -c "print($d*$amp)")" >/dev/null
    sed "s/^{/{\"pattern\":$k,\"amplitude_deg\":$amp,/" "$part" >> "$OUT"
    rm -f "$part"
  done
done
python3 - "$OUT" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
pat = ["+ - + - (paper)", "- + - +", "+ + - -", "- - + +"]
ctrl = ["baseline", "zmp_only", "pid", "fuzzy", "capture_step"]
print("| amplitude, pattern of (9, 15, 16, 22) | " + " | ".join(ctrl) + " |")
print("|---|" + "---|" * len(ctrl))
seen = set()
for r in rows:
    key = (r["amplitude_deg"], r["pattern"])
    if key in seen:
        continue
    seen.add(key)
    cells = []
    for c in ctrl:
        m = next(x for x in rows if (x["amplitude_deg"], x["pattern"], x["controller"]) == (*key, c))
        mm = m.get("metrics", m)
        if mm.get("fell"):
            cell = f"fell {mm['fall_s']:.2f} s (step {mm['fall_step']})"
        else:
            cell = f"{mm.get('steps_completed', '?')} steps"
            if "above the ground" in mm["outcome"]:
                cell += ", then the swing foot did not land"
            if mm.get("recovered_at_step"):
                cell += f", recovered at step {mm['recovered_at_step']}"
        cells.append(cell)
    amp, k = key
    print(f"| {amp} deg, {pat[k] if amp else '(none)'} | " + " | ".join(cells) + " |")
    if amp == 0:
        # 0 deg: the four patterns are the same run
        seen.update({(0, j) for j in range(4)})
PY
echo "lines: $OUT" >&2
