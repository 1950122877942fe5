#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Blends at scale over an all-pairs store on a Slurm cluster (README "Blends at scale"): one MPI
# rank per node, oneTBB on every core of it. Rank 0 dispatches the (pair, path) tasks and is the
# single writer of the blend run RESULTS/blends/RUN.
#
#   sbatch deploy/slurm/blends.sbatch /shared/collection.results --pairs nearest:5 --paths 100 --inbetweens 20 --run night1
#
# RESULTS (made by allpairs.sbatch) must be on the shared filesystem, readable at the same path on
# every node. Resubmitting the same command continues the run; committed paths are never recomputed.
#SBATCH --job-name=topomorph-blends
#SBATCH --nodes=16
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=08:00:00
#SBATCH --signal=B:USR1@120
#SBATCH --output=topomorph-blends-%j.log
#SBATCH --requeue
set -euo pipefail

results="${1:?usage: sbatch blends.sbatch RESULTS [blends flags, e.g. --pairs nearest:5 --paths 100 --run NAME]}"
shift 1
topomorph="${TOPOMORPH:-topomorph}"

# The run folder of these flags (--run NAME, default "default"): continued when it exists.
run=default
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [ "${args[$i]}" = "--run" ] && [ $((i + 1)) -lt ${#args[@]} ] && run="${args[$((i + 1))]}"
done
resume=()
[ -f "$results/blends/$run/manifest.json" ] && resume=(--resume)

# srun 22.05 does not pass --cpus-per-task on from sbatch (ECOSYSTEM-NOTES 5): say it again, or
# every rank is bound to one core and its oneTBB arena runs a single thread.
srun --cpus-per-task="$SLURM_CPUS_PER_TASK" --cpu-bind=none --kill-on-bad-exit=1 \
  "$topomorph" blends "$results" --threads "$SLURM_CPUS_PER_TASK" "${resume[@]}" "$@" &
pid=$!
# Slurm's warning signal reaches this batch shell (B:USR1): pass it on so rank 0 commits the paths
# in flight and exits 75 before the time limit.
trap 'kill -USR1 "$pid" 2>/dev/null || true' USR1
set +e
wait "$pid"; code=$?
while kill -0 "$pid" 2>/dev/null; do wait "$pid"; code=$?; done
set -e

if [ "$code" -eq 75 ]; then
  echo "blends interrupted with its work committed; requeueing to resume" >&2
  scontrol requeue "$SLURM_JOB_ID"
fi
"$topomorph" store info "$results" || true
exit "$code"
