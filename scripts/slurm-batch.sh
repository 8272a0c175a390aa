#!/bin/bash
# A sweep spread over a Slurm job array: task I of N runs shard I/N into its own file.
# Submit:  sbatch --array=1-8 scripts/slurm-batch.sh
# Then:    sim merge results/shard-*.jsonl --out results/all.jsonl && sim report results/all.jsonl
#SBATCH --job-name=graspsim-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=results/slurm-%A_%a.log
set -euo pipefail
mkdir -p results
N=${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=1-N}
I=${SLURM_ARRAY_TASK_ID}
# Rerunning a task (requeue, preemption) resumes its shard: finished trials are skipped.
./target/release/sim batch --scene clutter --trials 200 --seed 1000 --grasp oracle,ggcnn,hggcnn-s \
    --split unseen --jobs "${SLURM_CPUS_PER_TASK}" --shard "${I}/${N}" --quiet \
    --out "results/shard-${I}-of-${N}.jsonl"
