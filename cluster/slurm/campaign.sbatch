#!/usr/bin/env bash
# A walk-sim campaign as a Slurm array job: one array task per shard (docs/SCENARIOS.md
# "Campaigns on a cluster"). walk-sim takes its shard from SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN
# of SLURM_ARRAY_TASK_COUNT, so any --array range works (0-3, 1-4). Every task writes
# $OUT/shard-I-of-N.json; a task that dies is re-run by Slurm (--requeue) and rewrites its file.
#
#   sbatch --array=0-3 --export=ALL,CAMPAIGN=scenarios/campaigns/small_200.yaml,OUT=/shared/campaign cluster/slurm/campaign.sbatch
#   walk-sim campaign-merge /shared/campaign        # when the array has finished (sbatch --dependency=afterok:<id>)
#
# WALK_SIM: the walk-sim program (default: on PATH, else build/clients/walk_sim/walk-sim).
#SBATCH --job-name=walk-campaign
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --requeue
#SBATCH --output=walk-campaign-%A_%a.out
set -euo pipefail
: "${CAMPAIGN:?set CAMPAIGN to the campaign file}"
: "${OUT:?set OUT to the (shared) output folder}"
WALK_SIM=${WALK_SIM:-$(command -v walk-sim || echo "${SLURM_SUBMIT_DIR:-.}/build/clients/walk_sim/walk-sim")}
exec "$WALK_SIM" campaign "$CAMPAIGN" --out "$OUT"
