#!/usr/bin/env bash
# Frame times of the real workbench window under Xvfb at 1280x800 while scrubbing (one sample
# per frame), for each central tab, and cycling through them (a new tab every 20 frames).
# Needs xvfb-run and a Vulkan/GL driver (lavapipe in CI).
# The issue's target on the software adapter: no frame over 50 ms while scrubbing.
#   scripts/bench_workbench_frames.sh [frames]   (default 120)
set -euo pipefail
cd "$(dirname "$0")/.."
frames="${1:-120}"
cargo build --release --quiet
bin=target/release/halfstep
XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
export XDG_RUNTIME_DIR
for tab in 3d plots fuzzy cycle; do
  cfg="$(mktemp -d)"
  line=$(HALFSTEP_CONFIG_DIR="$cfg" HALFSTEP_SMOKE_FRAMES="$frames" HALFSTEP_SMOKE_TAB="$tab" \
    xvfb-run -a -s "-screen 0 1280x800x24" "$bin" 2>&1 | grep "frames, median" || true)
  echo "$tab: ${line:-no result}"
  rm -rf "$cfg"
done
