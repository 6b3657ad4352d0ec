#!/usr/bin/env bash
# Slurm job array: task K of N solves `--shard K/N` of the instances into runs/JOB/shard-K.
# Submit, then merge once every task has ended (whatever their status):
#   jid=$(sbatch --parsable --array=1-16 bench/slurm-array.sh ../shared/instances/challenge 300)
#   sbatch --dependency=afterany:$jid --wrap "nonobtuse best runs/$jid --instances ../shared/instances/challenge -o best/"
# Arguments: INSTANCES [SECONDS-PER-INSTANCE] [more solve arguments…]. NONOBTUSE overrides the
# binary (default: nonobtuse on PATH). At the time limit Slurm sends SIGTERM (then SIGKILL
# after KillWait, 30 s by default): solve stops within about a second, verifies and writes the
# running instance's best, and exits 143; instances not started yet are listed in the log.
#SBATCH --job-name=nonobtuse
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=runs/slurm-%A_%a.log
set -euo pipefail
INSTANCES="${1:?usage: sbatch --array=1-N bench/slurm-array.sh INSTANCES [SECONDS] [SOLVE-ARGS...]}"
SECONDS_PER="${2:-60}"
shift $(( $# >= 2 ? 2 : 1 ))
BIN="${NONOBTUSE:-nonobtuse}"
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-N}"
N="${SLURM_ARRAY_TASK_COUNT}"
K=$(( SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1 ))
OUT="runs/${SLURM_ARRAY_JOB_ID}/shard-${K}"
mkdir -p "$OUT"
# exec: solve itself receives Slurm's SIGTERM. --jobs uses the task's cores as a portfolio.
exec "$BIN" solve "$INSTANCES" --shard "$K/$N" -o "$OUT" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --time "$SECONDS_PER" "$@"
