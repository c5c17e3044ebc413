#!/usr/bin/env bash
# The fuzz step of CI (issue 21): build every libFuzzer target (cargo-fuzz, nightly, ASan) and
# run each for HALFSTEP_FUZZ_SECONDS (default 30: issue 21's 30-60 s) from its committed corpus. A crash, a failed
# check, a leak, a timeout (-timeout=10 s per input) or an out-of-memory (2 GiB) fails the
# step; the input is left in fuzz/artifacts/<target>/. New inputs go to a scratch folder
# (HALFSTEP_FUZZ_WORK, default fuzz/target/corpus-work), never into the committed corpus.
# Without a nightly toolchain the libFuzzer part is skipped with a line saying so; the corpora
# and regression inputs still replay on stable in `cargo test` (tests/fuzz_corpus.rs).
set -euo pipefail
cd "$(dirname "$0")"
SECS="${HALFSTEP_FUZZ_SECONDS:-30}"
TARGET_DIR="${HALFSTEP_FUZZ_TARGET_DIR:-$PWD/target}"
WORK="${HALFSTEP_FUZZ_WORK:-$TARGET_DIR/corpus-work}"
if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz: SKIPPED the libFuzzer targets: no nightly toolchain (cargo +nightly); the corpora still replay in cargo test (tests/fuzz_corpus.rs)"
  exit 0
fi
cargo +nightly --version
if ! cargo fuzz --version >/dev/null 2>&1; then
  # Measured: 2 min 56 s on the 2-core machine (load ~3).
  echo "fuzz: installing cargo-fuzz"
  time cargo install cargo-fuzz --locked
fi
cargo fuzz --version
start=$(date +%s)
cargo +nightly fuzz build --target-dir "$TARGET_DIR"
echo "fuzz: built every target in $(( $(date +%s) - start )) s"
for t in $(cargo fuzz list); do
  mkdir -p "$WORK/$t" "artifacts/$t"
  echo "fuzz: $t for ${SECS} s"
  log="$WORK/$t.log"
  set +e
  cargo +nightly fuzz run --target-dir "$TARGET_DIR" "$t" "$WORK/$t" "corpus/$t" -- \
    -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 -dict="dict/$t.dict" \
    -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  grep -E "^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::number_of_executed_units" "$log" || true
  if [ "$rc" != "0" ]; then
    grep -E -A3 "panicked at|^==[0-9]+==ERROR|^SUMMARY" "$log" | head -n 40 || true
    echo "fuzz: target $t FAILED (exit $rc); the input is in fuzz/artifacts/$t/"
    exit 1
  fi
done
echo "fuzz: every target ran ${SECS} s clean in $(( $(date +%s) - start )) s (build included)"
