#!/usr/bin/env bash
# A sweep as a Slurm job array: four tasks, each one shard of the same sweep, then one job that
# joins them. mimic reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT / SLURM_ARRAY_TASK_MIN,
# so every task runs the same command. Submit from a shared folder:
#
#   sbatch examples/cluster/slurm-sweep.sh
#   sbatch --dependency=afterok:<array job id> --wrap \
#     'mimic sweep merge sweep-part-*.csv --out sweep.csv'
#
# A task that was preempted or timed out keeps its finished rows: resubmit the same array with
# --resume (already in the command below: on a first run there is nothing to resume).
#SBATCH --job-name=mimic-sweep
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=mimic-sweep-%a.log
set -euo pipefail
mimic sweep --n 3,6,13,50 --count 2500 --seed 0 --quiet --resume \
  --out "sweep-part-${SLURM_ARRAY_TASK_ID}.csv"
