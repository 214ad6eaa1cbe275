#!/bin/bash
# Runs one tofir dataset or one tofir sweep as N shards with a Slurm job array (docs/deploy.md):
# task i runs `--shard i/N` into its own folder; --resume lets a requeued task keep the frames
# (or sweep runs) it finished.
#   sbatch deploy/slurm-array.sh                                  # a dataset, one task per shard
#   sbatch --export=ALL,WORK=sweep,OUT=out/sweep deploy/slurm-array.sh   # a sweep
#   sbatch --dependency=afterok:<jobid> --wrap "tofir dataset merge out/train/shard-* --out out/train/merged"
#   sbatch --dependency=afterok:<jobid> --wrap "tofir sweep merge out/sweep/shard-* --out out/sweep/merged"
# The shard count N is the array's task count (SLURM_ARRAY_TASK_COUNT): change --array (or pass
# `sbatch --array=0-15`) and nothing else. The array must be 0..N-1 with step 1 (a %limit such as
# `--array=0-15%4` is fine). Edit WORK, OUT, and FRAMES and SPEC (dataset) or SCENARIO and GRID
# (sweep), here or with --export.
#SBATCH --job-name=tofir-shards
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=tofir-shards-%A_%a.log
set -euo pipefail

SHARDS=${SLURM_ARRAY_TASK_COUNT:?run this through sbatch as a job array (--array=0-N-1)}
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != $((SHARDS - 1)) ]; then
  echo "slurm-array.sh: the array must be 0-$((SHARDS - 1)) (one task per shard)" >&2
  exit 2
fi
WORK=${WORK:-dataset}  # dataset | sweep
SHARD="${SLURM_ARRAY_TASK_ID}/${SHARDS}"
THREADS=${SLURM_CPUS_PER_TASK:-2}

case "$WORK" in
  dataset)
    FRAMES=${FRAMES:-20000}
    SPEC=${SPEC:-assets/datasets/mine_people.yaml}
    OUT=${OUT:-out/train}
    exec tofir dataset "$SPEC" --frames "$FRAMES" --shard "$SHARD" --resume --threads "$THREADS" \
      --out "$OUT/shard-${SLURM_ARRAY_TASK_ID}"
    ;;
  sweep)
    SCENARIO=${SCENARIO:-assets/tests/dust/cpna50_v3.yaml}
    # The grid options (docs/sweep.md), split at spaces without globbing ([i] needs no quotes).
    GRID=${GRID:---set vehicle.speed_mps=1,3,5 --set media[0].visibility_m=5,10,20,40 --repeats 3}
    OUT=${OUT:-out/sweep}
    set -f
    read -r -a grid <<<"$GRID"
    exec tofir sweep "$SCENARIO" "${grid[@]}" --shard "$SHARD" --resume --jobs 1 \
      --threads "$THREADS" --out "$OUT/shard-${SLURM_ARRAY_TASK_ID}"
    ;;
  *)
    echo "slurm-array.sh: WORK must be dataset or sweep, got '$WORK'" >&2
    exit 2
    ;;
esac
