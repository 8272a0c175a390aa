#!/usr/bin/env bash
# Paper 002 (the single-grasp direct-regression net, ../shared/papers/002_*) reproduced here:
# the `regressor` net trained on the single-tool training set, scored with the rectangle
# metric image-wise (held-out images of the training tools) and object-wise (unseen tools),
# then run closed loop on the benchmark's single-unseen test seeds.
#
# Usage: scripts/reproduce-002.sh [OUT_DIR]     (default: results/papers/002), then `make tables`
# Environment (defaults are the full run; the test suite runs a tiny one):
#   DATA=data/d435       datasets, made as scripts/train-shipped.sh makes them (shared with it)
#   WEIGHTS=data/weights the regressor's weights (233 MB: not committed, regenerated here)
#   COUNT=2400 UNSEEN=400 images in the training and unseen sets
#   EPOCHS=8 STEPS=      epochs, and steps per epoch (empty: one pass over the training images)
#   TRIALS=200           closed-loop trials (seeds 510000.., the single-unseen scenario's)
#   JOBS=2 BATCH=8
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/papers/002}
DATA=${DATA:-data/d435}
WEIGHTS=${WEIGHTS:-data/weights}
COUNT=${COUNT:-2400}
UNSEEN=${UNSEEN:-400}
EPOCHS=${EPOCHS:-8}
STEPS=${STEPS:-}
TRIALS=${TRIALS:-200}
JOBS=${JOBS:-2}
BATCH=${BATCH:-8}
mkdir -p "$OUT" "$DATA" "$WEIGHTS"

gen() { [ -f "$DATA/$1/index.json" ] || "$SIM" dataset "${@:2}" --sensor d435 --jobs "$JOBS" --out "$DATA/$1"; }
gen single-seen   --scene single --count "$COUNT"  --views 4 --seed 1000000
gen single-unseen --scene single --count "$UNSEEN" --views 4 --seed 2000000 --split unseen

# The paper: one random ground-truth rectangle per image and step, its weighted squared
# errors, dropout 0.5; Adam at the regressor's default 1e-5 (the paper's SGD rate of 5e-4 with
# Adam diverges), whole 300x300 images resized to its 224x224 input.
"$SIM" train --net regressor --data "$DATA/single-seen" --batch "$BATCH" --seed 1 --max-val 100 \
  --epochs "$EPOCHS" ${STEPS:+--steps-per-epoch "$STEPS"} --out "$WEIGHTS/regressor.bpk" 2>&1 | tee "$OUT/train.log"

"$SIM" eval --net regressor --weights "$WEIGHTS/regressor.bpk" --data "$DATA/single-seen" --split image --json > "$OUT/eval-image.json"
"$SIM" eval --net regressor --weights "$WEIGHTS/regressor.bpk" --data "$DATA/single-unseen" --split object --json > "$OUT/eval-object.json"

# Closed loop on the benchmark's single-unseen test seeds; its other sources' lines are in
# results/standard/single-unseen.jsonl, made with the same settings.
"$SIM" batch --scene single --split unseen --seed 510000 --trials "$TRIALS" --grasp regressor \
  --weights-dir "$WEIGHTS" --jobs "$JOBS" --quiet --out "$OUT/single-unseen.jsonl"

# The paper's numbers beside these: `<!-- table: results/papers/002 -->` in the README.
cp "$WEIGHTS/regressor.bpk.ckpt/state.json" "$OUT/train-state.json"
cp benchmarks/papers/002.json "$OUT/paper.json"
"$SIM" report --markdown-table "$OUT"
