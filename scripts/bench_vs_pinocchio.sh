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
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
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
def hs(k, stat=""):  # best over the halfstep runs of the median ("") or of the min ("_min")
    xs = [r.get(f"{k}{stat}_ns") for r in hs_runs]
    return None if None in xs else min(xs)
def pbest(keys):  # best Pinocchio variant (by median): label, median, min
    lab, k = min(keys, key=lambda t: pin[f"{t[1]}_ns"])
    return lab, pin[f"{k}_ns"], pin[f"{k}_min_ns"]
rows = [
    ("rnea", pbest([("", "rnea")]), "rnea"),
    ("aba", pbest([("LOCAL", "aba"), ("WORLD", "aba_world")]), "aba"),
    ("crba", pbest([("LOCAL", "crba"), ("WORLD", "crba_world")]), "crba"),
    ("forward kinematics (q,v,a)", pbest([("", "fk")]), "forward_kinematics"),
    ("center of mass", pbest([("", "com")]), "com"),
]
print(f"\nns per call, median (min); halfstep: best of {len(hs_runs)} runs; ratio = pinocchio / halfstep")
print(f"{'function':<27} {'pin variant':>11} {'pinocchio':>17} {'halfstep':>17} {'ratio med':>9} {'ratio min':>9}")
for name, (var, pm, pmin), k in rows:
    hm, hmin = hs(k), hs(k, "_min")
    rmin = f"{pmin / hmin:.2f}" if hmin else "-"
    hmin_s = f"({hmin:.0f})" if hmin else ""
    print(f"{name:<27} {var:>11} {pm:>9.0f} ({pmin:>5.0f}) {hm:>9.0f} {hmin_s:>7} {pm / hm:>9.2f} {rmin:>9}")
runs = ", ".join(f"{r['rnea_ns']:.0f}" for r in hs_runs)
print(f"Pinocchio: aba LOCAL {pin['aba_ns']:.0f} / WORLD {pin['aba_world_ns']:.0f}, crba LOCAL "
      f"{pin['crba_ns']:.0f} / WORLD {pin['crba_world_ns']:.0f} ns. halfstep: zmp {hs('zmp'):.0f} ns, "
      f"rnea median per run {runs}")
EOF
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg) (on $(nproc) cores; above ~$(nproc) the timings are contended)"
