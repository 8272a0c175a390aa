#!/usr/bin/env bash
# Paper 003 (GG-CNN and GG-CNN2 reproduced in PyBullet, ../shared/papers/003_*) in graspsim's
# closed loop: the shipped GG-CNN and GG-CNN2 on the benchmark's single-unseen test seeds with
# the paper's recipe (one prediction, width + 10 px, the grasp at half the observed height:
# --open-loop --placement z-half) and with its height rule in our closed loop
# (--placement z-half), beside the benchmark's pad-fit closed loop on the same seeds
# (results/standard/single-unseen.jsonl). Then its EGAD experiment on the graded object set
# (scene `graded`: difficulty A-G x complexity 0-6, consecutive seeds sweeping the 49 objects),
# with the paper's recipe and with our closed loop (and there also hggcnn-s and the verified
# oracle), as a grid of success per object.
# Prediction times are the grasp source's latencies.
#
# Usage: scripts/reproduce-003.sh [OUT_DIR]     (default: results/papers/003), then `make tables`
# Environment: TRIALS=100 (per net and recipe, seeds 510000..), GRADED=196 (graded trials per
# net and recipe, seeds 560000..: 4 per object), JOBS=2, WEIGHTS=weights
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/papers/003}
TRIALS=${TRIALS:-100}
GRADED=${GRADED:-196}
JOBS=${JOBS:-2}
WEIGHTS=${WEIGHTS:-weights}
mkdir -p "$OUT"
run() {
  "$SIM" batch --weights-dir "$WEIGHTS" --jobs "$JOBS" --quiet --out "$OUT/$1.jsonl" "${@:2}"
}
unseen=(--scene single --split unseen --seed 510000 --trials "$TRIALS")
graded=(--scene graded --seed 560000 --trials "$GRADED")
run open-loop-z-half "${unseen[@]}" --grasp ggcnn,ggcnn2 --open-loop --placement z-half
run closed-loop-z-half "${unseen[@]}" --grasp ggcnn,ggcnn2 --placement z-half
run graded-open-loop-z-half "${graded[@]}" --grasp ggcnn,ggcnn2 --open-loop --placement z-half
# Our closed loop on the graded set also runs the default net and the verified oracle: which
# objects the 2F-85 can hold at all (the ceiling), against what the nets find.
run graded-closed-loop "${graded[@]}" --grasp ggcnn,ggcnn2,hggcnn-s,oracle-verified
cp benchmarks/papers/003.json "$OUT/paper.json"
"$SIM" report --markdown-table "$OUT"
