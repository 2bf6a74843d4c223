#!/bin/bash
# run.sbatch: one shard of a wearwork study per task of a SLURM job array (docs/CLUSTER.md).
# Copy it into the project folder (the one holding studies/) and submit from there:
#   cp scripts/run.sbatch . && mkdir -p logs && sbatch run.sbatch
# A task that was cancelled, failed or timed out: sbatch --array=K run.sbatch (it resumes).
#SBATCH --job-name=wearwork
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --output=logs/%A_%a.out
set -euo pipefail
# Every setting can be given in the environment of sbatch, e.g. SAMPLES=64 sbatch run.sbatch
STUDY=${STUDY:-studies/delaune2000.yaml}
TASKS=${TASKS:-16}                        # the shard count N: the --array above is 0..N-1
SHARDS=${SHARDS:-reports/delaune2000-shards}
SAMPLES=${SAMPLES:-}                      # empty: the study's own sample count
ARGS=${ARGS:-}                            # more options for `wearwork run`, e.g. --set mu=0.2
if ! command -v wearwork >/dev/null; then
  echo "run.sbatch: wearwork is not on PATH (cargo install --path . puts it in ~/.cargo/bin)" >&2
  exit 2
fi
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "run.sbatch: not a task of a SLURM job array: submit it with sbatch run.sbatch" >&2
  exit 2
fi
if [ ! -f "$STUDY" ]; then
  echo "run.sbatch: no $STUDY in $(pwd): submit from the project folder, or set STUDY to an absolute path" >&2
  exit 2
fi
# the shard count is given, not taken from the array: a resubmitted task (an array of one)
# keeps its shard; --resume makes the first run and every rerun the same command
# shellcheck disable=SC2086
exec wearwork run "$STUDY" --shard "${SLURM_ARRAY_TASK_ID}/${TASKS}" --resume \
  --out "${SHARDS}/${SLURM_ARRAY_TASK_ID}" ${SAMPLES:+--samples "$SAMPLES"} $ARGS
