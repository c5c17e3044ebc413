#!/usr/bin/env bash
# Issue 23's findings table: the paper's experiment (5 deg, the paper's sign pattern, one
# half-step) on the built-in body, Talos and the Unitree G1, per controller: balance (ZMP in the
# sole) / small (the perturbed joints' error ends below its start) / capture point kept in the
# reachable region. The robots' scenarios find their URDFs on ROS_PACKAGE_PATH: set it (or pass
# the folder, or set HALFSTEP_ROBOTS_DIR as the tests do) to example-robot-data's
# `share/example-robot-data/robots` (see .ci/run).
# Usage: scripts/robot_findings.sh [path/to/halfstep] [ROBOTS_DIR]
set -euo pipefail
BIN="${1:-target/release/halfstep}"
ROBOTS="${2:-${ROS_PACKAGE_PATH:-${HALFSTEP_ROBOTS_DIR:-}}}"
if [ -n "$ROBOTS" ]; then export ROS_PACKAGE_PATH="$ROBOTS"; fi
OUT="$(mktemp -d)"
"$BIN" compare --json > "$OUT/paper.json"
"$BIN" compare scenarios/talos-pid.toml --json > "$OUT/talos.json"
"$BIN" compare scenarios/g1-pid.toml --json > "$OUT/g1.json"
python3 - "$OUT" <<'PY'
import json, os, sys
d = sys.argv[1]
ctrl = ["baseline", "zmp_only", "pid", "fuzzy", "capture_step"]
print("| robot (scenario) | " + " | ".join(ctrl) + " |")
print("|---|" + "---|" * len(ctrl))
for name, f in [("built-in body, 54 joints, 75 kg (paper-pid)", "paper"),
                ("Talos, 35 joints, 90.3 kg (talos-pid)", "talos"),
                ("Unitree G1, 32 joints, 33.3 kg (g1-pid)", "g1")]:
    c = json.load(open(os.path.join(d, f + ".json")))
    cells = []
    for k in ctrl:
        m = c[k]
        bal = "kept" if m["balance_kept"] else "lost"
        small = "small" if m["perturbed_error_diminishing"] else "not small"
        left = m["capture_point_left_region_s"]
        xi = "ξ kept" if left is None else f"ξ lost at {left:.3f} s"
        cells.append(f"{bal} / {small} / {xi}; ZMP RMS {m['zmp_dev_rms_mm']:.1f} mm")
    print(f"| {name} | " + " | ".join(cells) + " |")
PY
rm -rf "$OUT"
