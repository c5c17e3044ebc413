#!/usr/bin/env bash
# Side-by-side speed: Pinocchio C++ (-O3 -march=native, header-only templates) vs halfstep, on
# halfstep's own URDF export, in one session on one machine.
#
# Usage: scripts/bench_vs_pinocchio.sh [HALFSTEP_BINARY]   (default target/release/halfstep)
# Environment:
#   WORK=/tmp/pincheck                       scratch dir (copy of the anchors' pinocchio_cpp, URDF, logs)
#   ANCHORS=/work/shared/anchors/pinocchio_cpp   bench.cpp + build.sh (copied, never written)
#   PIN_PREFIX=/work/pinvenv/lib/python3.11/site-packages/cmeel.prefix   pin wheel's cmeel prefix
#                                              (needs cmeel-urdfdom-headers; Eigen: apt libeigen3-dev)
#   PIN_N=20000 PIN_REPS=15                    bench_native arguments
#   HS_RUNS=3                                  halfstep bench --json runs (the best median is used)
#   PYTHON=/work/pinvenv/bin/python            for the JSON arithmetic (any python3 works)
# Builds bench_native only when missing (~3.5 min on 2 cores). Ratio = pinocchio_ns / halfstep_ns
# (> 1: halfstep faster). ABA and CRBA take the better of Pinocchio's LOCAL and WORLD conventions.
set -euo pipefail
HS="$(realpath "${1:-target/release/halfstep}")"
WORK="${WORK:-/tmp/pincheck}"
ANCHORS="${ANCHORS:-/work/shared/anchors/pinocchio_cpp}"
PIN_PREFIX="${PIN_PREFIX:-/work/pinvenv/lib/python3.11/site-packages/cmeel.prefix}"
PIN_N="${PIN_N:-20000}"; PIN_REPS="${PIN_REPS:-15}"; HS_RUNS="${HS_RUNS:-3}"
PYTHON="${PYTHON:-/work/pinvenv/bin/python}"; command -v "$PYTHON" >/dev/null || PYTHON=python3
[ -x "$HS" ] || { echo "no halfstep binary at $HS (cargo build --release)" >&2; exit 1; }
mkdir -p "$WORK"
CPP="$WORK/pinocchio_cpp"
if [ ! -x "$CPP/bench_native" ]; then
  mkdir -p "$CPP"
  cp "$ANCHORS/bench.cpp" "$ANCHORS/build.sh" "$CPP/"
  # Build bench_native only (build.sh builds bench_lib too, in parallel).
  sed -e '/^build bench_lib/d' -e 's/^wait \$p1; wait \$p2$/wait $p1/' "$CPP/build.sh" > "$CPP/build_native_only.sh"
  chmod +x "$CPP/build_native_only.sh"
  if [ ! -f /usr/include/eigen3/Eigen/Core ] && [ -z "${EIGEN_INC:-}" ]; then
    echo "Eigen headers missing: apt-get install -y libeigen3-dev" >&2; exit 1
  fi
  echo "building bench_native (several minutes) ..."
  "$CPP/build_native_only.sh" "$PIN_PREFIX"
fi

URDF="$WORK/halfstep.urdf"
"$HS" export-urdf -o "$URDF"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
echo "halfstep: $HS"
echo "pinocchio: $CPP/bench_native $URDF $PIN_N $PIN_REPS"
: > "$WORK/halfstep_bench.jsonl"
# Interleave: halfstep, pinocchio, halfstep, halfstep, so drift on a shared box shows up in both.
"$HS" bench --json | tee -a "$WORK/halfstep_bench.jsonl"
"$CPP/bench_native" "$URDF" "$PIN_N" "$PIN_REPS" | tee "$WORK/pinocchio_bench.txt"
for _ in $(seq 2 "$HS_RUNS"); do "$HS" bench --json | tee -a "$WORK/halfstep_bench.jsonl"; done

"$PYTHON" - "$WORK/pinocchio_bench.txt" "$WORK/halfstep_bench.jsonl" <<'EOF'
import json, sys
pin = json.loads([l for l in open(sys.argv[1]) if l.startswith("{")][-1])
hs_runs = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
def hs(k):  # best (lowest) median over the runs, and all of them
    xs = [r[k] for r in hs_runs]
    return min(xs), xs
rows = [
    ("rnea", min([("rnea", pin["rnea_ns"])], key=lambda t: t[1]), "rnea_ns"),
    ("aba", min([("LOCAL", pin["aba_ns"]), ("WORLD", pin["aba_world_ns"])], key=lambda t: t[1]), "aba_ns"),
    ("crba", min([("LOCAL", pin["crba_ns"]), ("WORLD", pin["crba_world_ns"])], key=lambda t: t[1]), "crba_ns"),
    ("forward kinematics (q,v,a)", ("", pin["fk_ns"]), "forward_kinematics_ns"),
    ("center of mass", ("", pin["com_ns"]), "com_ns"),
]
print(f"\n{'function':<28} {'pinocchio ns':>14} {'halfstep ns (best; all runs)':>36} {'pin/halfstep':>13}")
for name, (var, p), k in rows:
    h, xs = hs(k)
    lab = f"{p:.0f}" + (f" {var}" if var not in ("", "rnea") else "")
    print(f"{name:<28} {lab:>14} {h:>10.0f} ({', '.join(f'{x:.0f}' for x in xs)}){'':>2} {p / h:>12.2f}x")
print(f"(pinocchio medians of {pin['reps']} x {pin['N']} calls; also: aba LOCAL {pin['aba_ns']:.0f}, "
      f"WORLD {pin['aba_world_ns']:.0f}; crba LOCAL {pin['crba_ns']:.0f}, WORLD {pin['crba_world_ns']:.0f}; "
      f"halfstep zmp {hs('zmp_ns')[0]:.0f} ns)")
EOF
