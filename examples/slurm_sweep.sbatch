#!/bin/bash
# A halfstep sweep as a Slurm array job: task I of N runs `halfstep sweep --shard I/N` (every
# N-th point, starting at I) into its own file; no coordinator, and a failed or pre-empted task
# is rerun with --resume, which skips the points its file already holds.
#
#   sbatch --array=0-15 examples/slurm_sweep.sbatch                         # 16 shards
#   sbatch --array=3 --export=ALL,SHARDS=16 examples/slurm_sweep.sbatch     # rerun shard 3 (resumes)
#
# Then merge the shards into one file in point order (the lines of one unsharded
# `halfstep sweep` with the same arguments, in index order):
#
#   cat sweep-out/shard-*.jsonl | python3 -c 'import json,sys; L=sys.stdin.readlines(); \
#       L.sort(key=lambda l: json.loads(l)["index"]); sys.stdout.writelines(L)' > sweep.jsonl
#   # check: as many lines as points, no index twice
#   python3 -c 'import json,sys; I=[json.loads(l)["index"] for l in open("sweep.jsonl")]; \
#       assert len(I)==len(set(I)), "duplicate points"; print(len(I), "points")'
#
# (or, order aside, just `cat sweep-out/shard-*.jsonl > sweep.jsonl`). Edit PARAMS, the
# scenario and the resources below; HALFSTEP is the release binary (`cargo build --release`).
# Slurm is not run in CI; the sharding itself is tested (tests/sweep.rs, python/tests).
#SBATCH --job-name=halfstep-sweep
#SBATCH --cpus-per-task=8
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=sweep-out/slurm-%A_%a.log
set -euo pipefail

HALFSTEP=${HALFSTEP:-./target/release/halfstep}
SCENARIO=${SCENARIO:-scenarios/paper-fuzzy.toml}
OUT=${OUT:-sweep-out}
PARAMS=(
  --param control.zmp_pid.kp.2.max=0.25:2:8
  --param control.fuzzy.output_scale=0.1:1:10
  --controllers pid,fuzzy
)
mkdir -p "$OUT"
# Shard I of N: the array index; N is the array's size (or SHARDS, when rerunning some tasks).
I=${SLURM_ARRAY_TASK_ID:?run me with sbatch --array=0-(N-1)}
N=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run me with sbatch --array}}
"$HALFSTEP" sweep "$SCENARIO" "${PARAMS[@]}" -j "${SLURM_CPUS_PER_TASK:-0}" \
  --shard "$I/$N" -o "$OUT/shard-$I.jsonl" --resume
