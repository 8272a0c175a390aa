#!/usr/bin/env bash
# Paper 000 (HGG-CNN and its ablations, ../shared/papers/000_*) reproduced here: GG-CNN,
# Inception-GG-CNN, Dense-GG-CNN, HGG-CNN without squeeze-and-excitation and the full HGG-CNN
# (registered as ggcnn, inception-ggcnn, dense-ggcnn, hggcnn-nose, hggcnn), all at the paper's
# full width, trained under one recipe, then each scored with the rectangle metric image-wise
# (held-out images of the training tools) and object-wise (unseen tools), by tool type too.
#
# Usage: scripts/reproduce-000.sh [OUT_DIR]     (default: results/papers/000), then `make tables`
# Environment (defaults are the full run; the test suite runs a tiny one). The three 5.9-GMAC
# nets take about 1.2 s a step at a 192 px crop on two cores, so about an hour each here:
#   DATA=data/d435       datasets, made as scripts/reproduce-002.sh makes them (shared with it)
#   WEIGHTS=data/weights where the trained weights go (000-NET.bpk; not committed)
#   COUNT=2400 UNSEEN=400 images in the training and unseen sets
#   EPOCHS=12 STEPS=     epochs, and steps per epoch (empty: one pass over the training images);
#                        GG-CNN predicts no grasp at all for its first 4 epochs of this set (5: 17 %,
#                        7: 63 % on validation), so fewer would compare the others with an untrained net
#   CROP=192 BATCH=8     training crop and batch, the shipped weights' recipe
#   NETS="ggcnn inception-ggcnn dense-ggcnn hggcnn-nose hggcnn"   (the table also has rows for
#                        grconvnet, not in the paper, on the same images: NETS=grconvnet runs it)
#   JOBS=2
# Each net's training resumes from its checkpoint in WEIGHTS (an interrupted one goes on, a
# finished one returns at once, more EPOCHS add epochs); delete WEIGHTS/000-NET.bpk* to retrain.
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/papers/000}
DATA=${DATA:-data/d435}
WEIGHTS=${WEIGHTS:-data/weights}
COUNT=${COUNT:-2400}
UNSEEN=${UNSEEN:-400}
EPOCHS=${EPOCHS:-12}
STEPS=${STEPS:-}
CROP=${CROP:-192}
BATCH=${BATCH:-8}
NETS=${NETS:-ggcnn inception-ggcnn dense-ggcnn hggcnn-nose hggcnn}
JOBS=${JOBS:-2}
mkdir -p "$OUT" "$DATA" "$WEIGHTS"

gen() { [ -f "$DATA/$1/index.json" ] || "$SIM" dataset "${@:2}" --sensor d435 --jobs "$JOBS" --out "$DATA/$1"; }
gen single-seen   --scene single --count "$COUNT"  --views 4 --seed 1000000
gen single-unseen --scene single --count "$UNSEEN" --views 4 --seed 2000000 --split unseen

for net in $NETS; do
  w="$WEIGHTS/000-$net.bpk"
  # One recipe for every net: the same images, seed, epochs, steps per epoch, crop and batch.
  "$SIM" train --net "$net" --data "$DATA/single-seen" --batch "$BATCH" --seed 1 --max-val 100 \
    --epochs "$EPOCHS" ${STEPS:+--steps-per-epoch "$STEPS"} --crop "$CROP" --out "$w" 2>&1 | tee -a "$OUT/train-$net.log"
  cp "$w.ckpt/state.json" "$OUT/train-state-$net.json"
  "$SIM" eval --net "$net" --weights "$w" --data "$DATA/single-seen" --split image --json > "$OUT/eval-image-$net.json"
  "$SIM" eval --net "$net" --weights "$w" --data "$DATA/single-unseen" --split object --json > "$OUT/eval-object-$net.json"
done

# The paper's numbers beside these: `<!-- table: results/papers/000 -->` in the README.
cp benchmarks/papers/000.json "$OUT/paper.json"
"$SIM" report --markdown-table "$OUT"
