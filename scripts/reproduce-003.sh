#!/usr/bin/env bash
# Paper 003 (GG-CNN and GG-CNN2 reproduced in PyBullet, ../shared/papers/003_*) in graspsim's
# closed loop: the shipped GG-CNN and GG-CNN2 on the benchmark's single-unseen test seeds with
# the paper's recipe (one prediction, width + 10 px, the grasp at half the observed height:
# --open-loop --placement z-half) and with its height rule in our closed loop
# (--placement z-half), beside the benchmark's pad-fit closed loop on the same seeds
# (results/standard/single-unseen.jsonl). Prediction times are the grasp source's latencies.
#
# Usage: scripts/reproduce-003.sh [OUT_DIR]     (default: results/papers/003), then `make tables`
# Environment: TRIALS=100 (per net and recipe, seeds 510000..), JOBS=2, WEIGHTS=weights
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/papers/003}
TRIALS=${TRIALS:-100}
JOBS=${JOBS:-2}
WEIGHTS=${WEIGHTS:-weights}
mkdir -p "$OUT"
run() {
  "$SIM" batch --scene single --split unseen --seed 510000 --trials "$TRIALS" --grasp ggcnn,ggcnn2 \
    --weights-dir "$WEIGHTS" --jobs "$JOBS" --quiet --out "$OUT/$1.jsonl" "${@:2}"
}
run open-loop-z-half --open-loop --placement z-half
run closed-loop-z-half --placement z-half
cp benchmarks/papers/003.json "$OUT/paper.json"
"$SIM" report --markdown-table "$OUT"
