#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# All-pairs correspondence of a collection on a Slurm cluster: one MPI rank per node, oneTBB on
# every core of it. Rank 0 is the single writer of the result store (README, "Cluster use").
#
#   sbatch deploy/slurm/allpairs.sbatch /shared/collection /shared/collection.results [extra allpairs flags]
#
# COLLECTION must be readable at the same path on every node; RESULTS should be on the shared
# filesystem too, so a rerun anywhere can resume. Resubmitting the same command continues the run.
#SBATCH --job-name=topomorph-allpairs
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --signal=B:USR1@120
#SBATCH --output=topomorph-allpairs-%j.log
#SBATCH --requeue
set -euo pipefail

collection="${1:?usage: sbatch allpairs.sbatch COLLECTION RESULTS [allpairs flags]}"
results="${2:?usage: sbatch allpairs.sbatch COLLECTION RESULTS [allpairs flags]}"
shift 2
topomorph="${TOPOMORPH:-topomorph}"

# A store that already exists is continued; committed pairs are never recomputed.
resume=()
[ -f "$results/manifest.json" ] && resume=(--resume)

# srun 22.05 does not pass --cpus-per-task on from sbatch (ECOSYSTEM-NOTES 5): say it again, or
# every rank is bound to one core and its oneTBB arena runs a single thread.
srun --cpus-per-task="$SLURM_CPUS_PER_TASK" --cpu-bind=none --kill-on-bad-exit=1 \
  "$topomorph" allpairs "$collection" --out "$results" --threads "$SLURM_CPUS_PER_TASK" "${resume[@]}" "$@" &
pid=$!
# Slurm's warning signal reaches this batch shell (B:USR1): pass it on so rank 0 commits the shards
# in flight and exits 75 before the time limit.
trap 'kill -USR1 "$pid" 2>/dev/null || true' USR1
set +e
wait "$pid"; code=$?
# wait returns early when the trap fires: wait again for the real exit status.
while kill -0 "$pid" 2>/dev/null; do wait "$pid"; code=$?; done
set -e

if [ "$code" -eq 75 ]; then
  echo "allpairs interrupted with its work committed; requeueing to resume" >&2
  scontrol requeue "$SLURM_JOB_ID"
fi
"$topomorph" store info "$results" || true
exit "$code"
