#!/usr/bin/env bash
# Frame times of the real workbench window under Xvfb at 1280x800 while scrubbing (one sample
# per frame), for each central tab, and cycling through them (a new tab every 20 frames); then
# while dragging a membership function of the fuzzy system every frame (issue 20 item 3:
# HALFSTEP_SMOKE_DRAG), with the latency from the last drag step to its recording on screen.
# Needs xvfb-run and a Vulkan/GL driver (lavapipe in CI).
# Targets on the software adapter: no frame over 50 ms while scrubbing; while dragging p95
# <= 33 ms and the last drag step's recording on screen within 2x its re-simulation time.
#   scripts/bench_workbench_frames.sh [frames] [tabs]   (default 120; tabs default
#   "3d plots fuzzy cycle drag"; "drag" alone runs only the drag, 200 frames unless given)
set -euo pipefail
cd "$(dirname "$0")/.."
frames="${1:-120}"
tabs="${2:-3d plots fuzzy cycle drag}"
cargo build --release --quiet
bin="${CARGO_TARGET_DIR:-target}/release/halfstep"
XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
export XDG_RUNTIME_DIR
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
failed=0
for tab in $tabs; do
  cfg="$(mktemp -d)"
  if [ "$tab" = drag ]; then
    n="${1:-200}"
    out=$(HALFSTEP_CONFIG_DIR="$cfg" HALFSTEP_SMOKE_FRAMES="$n" HALFSTEP_SMOKE_DRAG=1 \
      HALFSTEP_SMOKE_TAB=fuzzy xvfb-run -a -s "-screen 0 1280x800x24" "$bin" 2>&1 || true)
    res=$(echo "$out" | grep "frames, median" || true)
    lat=$(echo "$out" | grep "halfstep: drag:" || true)
    echo "drag: ${res:-no result}"
    echo "drag: ${lat:-no latency line}"
    { [ -n "$res" ] && [ -n "$lat" ]; } || failed=1
  else
    line=$(HALFSTEP_CONFIG_DIR="$cfg" HALFSTEP_SMOKE_FRAMES="$frames" HALFSTEP_SMOKE_TAB="$tab" \
      xvfb-run -a -s "-screen 0 1280x800x24" "$bin" 2>&1 | grep "frames, median" || true)
    echo "$tab: ${line:-no result}"
    [ -n "$line" ] || failed=1
  fi
  rm -rf "$cfg"
done
# A tab or the drag without its result line (the window did not open, a tab name is unknown):
# exit 1, so that a run that measured nothing does not pass for one that did.
exit "$failed"
