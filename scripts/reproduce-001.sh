#!/usr/bin/env bash
# Paper 001 (GG-CNN and GG-CNN2 for surgical tools, ../shared/papers/001_*) reproduced here:
# GG-CNN and GG-CNN2 trained on RGB (the paper's input), on depth and on RGB-D, and the paper's
# four encoder-decoder variants of each on RGB (contractive, denoising, sparse, VAE), every
# variant under one recipe, scored with the rectangle metric object-wise (unseen tools, as the
# paper's Tab. 2: its test tools were of other categories than its training tools); then the
# RGB-trained nets with the paper's colour-segmentation grasp height in the closed loop, open
# loop as the paper ran them and in our closed loop, on the benchmark's test seeds for single
# seen, single unseen and clutter of 6 unseen tools.
#
# Usage: scripts/reproduce-001.sh [OUT_DIR]     (default: results/papers/001), then `make tables`
# Environment (defaults are the full run; the test suite runs a tiny one):
#   DATA=data/d435-rgb   datasets with colour images (the same seeds as scripts/reproduce-000.sh's)
#   WEIGHTS=data/weights where the trained weights go (001-VARIANT.bpk; not committed)
#   COUNT=2400 UNSEEN=400 images in the training and unseen sets
#   EPOCHS=12 STEPS=     epochs, and steps per epoch (empty: one pass over the training images)
#   CROP=192 BATCH=8     training crop and batch (paper 000's recipe, so the depth rows compare)
#   VARIANTS="ggcnn-rgb ggcnn-depth ..."  NET-INPUT[-PENALTY]; all fourteen by default
#   DENOISE=0.1 CONTRACTIVE=0.01 SPARSE=1 VAE=1   the penalties' weights. The paper gives none;
#                        these are not tuned on any score: input noise of a tenth of the colour
#                        range, a VAE's usual KL weight of 1, and for the other two the weight at
#                        which the term adds a few per cent to an untrained GG-CNN's loss on 16
#                        training images (contractive +7 %, sparse +2 %)
#   TRIALS=100 CLUTTER=10 closed-loop trials per pipeline (single: seeds 500000.. seen,
#                        510000.. unseen; clutter-6-unseen piles 530000..); 0 skips the closed loop
#   JOBS=2
# A variant whose results (eval-object-VARIANT.json and train-state-VARIANT.json) are in OUT
# is not trained again; its training otherwise resumes from its checkpoint in WEIGHTS. The
# closed loop runs the weights of ggcnn-rgb and ggcnn2-rgb, which OUT/weights/ keeps.
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/papers/001}
DATA=${DATA:-data/d435-rgb}
WEIGHTS=${WEIGHTS:-data/weights}
COUNT=${COUNT:-2400}
UNSEEN=${UNSEEN:-400}
EPOCHS=${EPOCHS:-12}
STEPS=${STEPS:-}
CROP=${CROP:-192}
BATCH=${BATCH:-8}
DENOISE=${DENOISE:-0.1}
CONTRACTIVE=${CONTRACTIVE:-0.01}
SPARSE=${SPARSE:-1}
VAE=${VAE:-1}
TRIALS=${TRIALS:-100}
CLUTTER=${CLUTTER:-10}
JOBS=${JOBS:-2}
all=""
for net in ggcnn ggcnn2; do
  all="$all $net-rgb $net-depth $net-rgbd $net-rgb-contractive $net-rgb-denoise $net-rgb-sparse $net-rgb-vae"
done
VARIANTS=${VARIANTS:-$all}
# A variant's net, input and training flags: NET-INPUT[-PENALTY].
parse() {
  IFS=- read -r net input penalty rest <<< "$1"
  case "$net:$input:${rest:-}" in
    ggcnn:rgb:|ggcnn:depth:|ggcnn:rgbd:|ggcnn2:rgb:|ggcnn2:depth:|ggcnn2:rgbd:) ;;
    *) echo "reproduce-001: variant '$1' is not NET-INPUT[-PENALTY] (nets ggcnn, ggcnn2; inputs rgb, depth, rgbd)" >&2; return 2 ;;
  esac
  case "${penalty:-}" in
    "") extra=() ;;
    contractive) extra=(--contractive "$CONTRACTIVE") ;;
    denoise) extra=(--denoise "$DENOISE") ;;
    sparse) extra=(--sparse "$SPARSE") ;;
    vae) extra=(--vae "$VAE") ;;
    *) echo "reproduce-001: variant '$1': penalty '$penalty' is none of contractive, denoise, sparse, vae" >&2; return 2 ;;
  esac
}
for v in $VARIANTS; do parse "$v" || exit 2; done
mkdir -p "$OUT" "$DATA" "$WEIGHTS"

gen() { [ -f "$DATA/$1/index.json" ] || "$SIM" dataset "${@:2}" --rgb --sensor d435 --jobs "$JOBS" --out "$DATA/$1"; }
gen single-seen   --scene single --count "$COUNT"  --views 4 --seed 1000000
gen single-unseen --scene single --count "$UNSEEN" --views 4 --seed 2000000 --split unseen

for v in $VARIANTS; do
  parse "$v"
  [ -f "$OUT/eval-object-$v.json" ] && [ -f "$OUT/train-state-$v.json" ] && continue
  w="$WEIGHTS/001-$v.bpk"
  "$SIM" train --net "$net" --input "$input" "${extra[@]}" --data "$DATA/single-seen" --batch "$BATCH" --seed 1 \
    --max-val 100 --epochs "$EPOCHS" ${STEPS:+--steps-per-epoch "$STEPS"} --crop "$CROP" --out "$w" 2>&1 | tee -a "$OUT/train-$v.log"
  cp "$w.ckpt/state.json" "$OUT/train-state-$v.json"
  "$SIM" eval --net "$net" --weights "$w" --data "$DATA/single-unseen" --split object --json > "$OUT/eval-object-$v.json"
  # The closed loop's two nets are kept with the results (GG-CNN-sized, a quarter of a MB each).
  if [ "$input" = rgb ] && [ -z "${penalty:-}" ]; then
    mkdir -p "$OUT/weights"
    cp "$w" "$OUT/weights/$net.bpk"
  fi
done

# The paper's pipeline in the closed loop: its RGB nets, its colour-segmentation height.
if [ "$TRIALS" -gt 0 ]; then
  for net in ggcnn ggcnn2; do
    [ -f "$OUT/weights/$net.bpk" ] || {
      echo "reproduce-001: no $OUT/weights/$net.bpk for the closed loop: train variant $net-rgb (delete $OUT/eval-object-$net-rgb.json to train it again)" >&2
      exit 2
    }
  done
  run() { "$SIM" batch --grasp ggcnn,ggcnn2 --weights-dir "$OUT/weights" --height colour-seg --jobs "$JOBS" --quiet --out "$OUT/$1.jsonl" "${@:2}"; }
  for pipeline in open-loop closed-loop; do
    loop=(); [ "$pipeline" = open-loop ] && loop=(--open-loop)
    run "single-seen-rgb-colour-seg-$pipeline" --scene single --split seen --seed 500000 --trials "$TRIALS" "${loop[@]}"
    run "single-unseen-rgb-colour-seg-$pipeline" --scene single --split unseen --seed 510000 --trials "$TRIALS" "${loop[@]}"
    if [ "$CLUTTER" -gt 0 ]; then
      run "clutter-6-unseen-rgb-colour-seg-$pipeline" --scene clutter --objects 6 --split unseen --seed 530000 \
        --trials "$CLUTTER" "${loop[@]}"
    fi
  done
fi

# The paper's numbers beside these: `<!-- table: results/papers/001 -->` in the README.
cp benchmarks/papers/001.json "$OUT/paper.json"
"$SIM" report --markdown-table "$OUT"
