#!/bin/bash
#SBATCH --job-name=els-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --output=els-sweep-%A_%a.out
els sweep --config scenarios/kappa-c.json --vary task.delta=0.05:2:64:log \
  --vary actuator.tau_m=5:40:64 --scheme direct --metric iae \
  --shard auto --out "shards/$SLURM_ARRAY_TASK_ID"
