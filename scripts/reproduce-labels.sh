#!/usr/bin/env bash
# Issue 19's label study: what physics-verified labels change. The single-tool training set and
# the unseen tools' test set are made twice from the same scenes (the same seeds, so the same
# images to the bit), once labelled by the analytic oracle (as the shipped weights were trained)
# and once by physics-verified grasps (`sim dataset --verify`). Each net is trained on each
# labelling under paper 000's recipe (scripts/reproduce-000.sh), scored with the rectangle
# metric, object-wise on the unseen tools, against both labellings (and, as a development score,
# image-wise on the training set's held-out images), and run in closed loop on the benchmark's
# unseen test seeds.
#
# Usage: scripts/reproduce-labels.sh [OUT_DIR]   (default: results/labels/training-v2), then `make tables`
# Environment (defaults are the full run; the test suite runs a tiny one):
#   DATA=data/labels     where the sets go: DATA/oracle/{single-seen,single-unseen}, DATA/verified/…
#   WEIGHTS=data/weights the trained weights, WEIGHTS/labels-LABELS/NET.bpk (not committed)
#   COUNT=2400 UNSEEN=400 images in the training and unseen sets (4 views per scene); checking
#                        every candidate costs about 5 s per single-tool scene on one core
#   FRESH=2              further unseen test sets of UNSEEN images each, from scenes no session had
#                        looked at before scoring on them: set k (1…FRESH) from seeds
#                        2500000 + 200000·(k−1), in DATA/LABELS/single-unseen-fresh (k = 1) or
#                        …-freshK, scored into eval-object-…-on-LABELS-fresh[K][-VIEWS].json; 0: none
#   SETS=1               training sets of COUNT images each; set k > 1 is DATA/LABELS/single-seen-k,
#                        scene seeds from 1000000 + 100000·(k−1)
#   LABELS="oracle verified"  the labellings to train on and score against
#   EPOCHS=12 STEPS= CROP=192 BATCH=8   paper 000's recipe (STEPS empty: one pass per epoch)
#   SCHEDULE=constant    the learning rate's schedule (`sim train --lr-schedule`; cosine anneals it)
#   SEED=1               the training seed (initialisation, batch order, augmentation)
#   MAX_VAL=100          held-out images of the training set validated after each epoch (`sim train
#                        --max-val`), the best epoch kept; all of them (480 of 2400) is the
#                        development set the runs are also scored on
#   WIDTH_WEIGHT=1       weight of the width map's MSE in the loss (`sim train --width-weight`)
#   WIDTH_LOSS=all       the pixels that MSE is averaged over: all, or the labelled grasps' only
#                        (`sim train --width-loss grasps`)
#   EMA=                 validate and keep a moving average of the weights with this decay per
#                        step (`sim train --ema`, e.g. 0.999); empty: the last step's weights
#   NETS="hggcnn-s ggcnn"
#   VIEWS="one dihedral" the test-time views each score is taken with (`sim eval --views`): one,
#                        and each image's maps averaged over the square's 8 symmetries; a score
#                        with views V other than one goes to eval-…-V.json
#   TRIALS=200           closed-loop single unseen tools per net and labelling (benchmark seeds 510000…)
#   PILES=0              closed-loop clutter-6 unseen piles per net and labelling (seeds 530000…)
#   JOBS=2
# Training resumes from each net's checkpoint in WEIGHTS; delete WEIGHTS/labels-* to retrain.
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/labels/training-v2}
DATA=${DATA:-data/labels}
WEIGHTS=${WEIGHTS:-data/weights}
COUNT=${COUNT:-2400}
UNSEEN=${UNSEEN:-400}
EPOCHS=${EPOCHS:-12}
STEPS=${STEPS:-}
CROP=${CROP:-192}
BATCH=${BATCH:-8}
SCHEDULE=${SCHEDULE:-constant}
SETS=${SETS:-1}
SEED=${SEED:-1}
MAX_VAL=${MAX_VAL:-100}
EMA=${EMA:-}
WIDTH_WEIGHT=${WIDTH_WEIGHT:-1}
WIDTH_LOSS=${WIDTH_LOSS:-all}
NETS=${NETS:-hggcnn-s ggcnn}
TRIALS=${TRIALS:-200}
PILES=${PILES:-0}
JOBS=${JOBS:-2}
FRESH=${FRESH:-2}
VIEWS=${VIEWS:-one dihedral}
LABELS=${LABELS:-oracle verified}
mkdir -p "$OUT"

gen() {
  local labels=$1 set=$2; shift 2
  local dir="$DATA/$labels/$set"
  [ -f "$dir/index.json" ] && return
  mkdir -p "$DATA/$labels"
  "$SIM" dataset "$@" $([ "$labels" = verified ] && echo --verify) --sensor d435 --jobs "$JOBS" --out "$dir"
}
seen() { [ "$1" = 1 ] && echo single-seen || echo "single-seen-$1"; }
fresh() { [ "$1" = 1 ] && echo fresh || echo "fresh$1"; }
for labels in $LABELS; do
  for k in $(seq 1 "$SETS"); do
    gen "$labels" "$(seen "$k")" --scene single --count "$COUNT" --views 4 --seed $((1000000 + 100000 * (k - 1)))
  done
  gen "$labels" single-unseen --scene single --count "$UNSEEN" --views 4 --seed 2000000 --split unseen
  for k in $(seq 1 "$FRESH"); do
    gen "$labels" "single-unseen-$(fresh "$k")" --scene single --count "$UNSEEN" --views 4 --seed $((2500000 + 200000 * (k - 1))) --split unseen
  done
done

# Closed loop with one net's weights trained on one labelling, each scenario its own results file.
trials() {
  local net=$1 train=$2
  run() {
    "$SIM" batch --grasp "$net" --weights-dir "$WEIGHTS/labels-$train" --jobs "$JOBS" --quiet \
      --out "$OUT/$1-$net-$train.jsonl" "${@:2}"
  }
  [ "$TRIALS" -gt 0 ] && run single-unseen --scene single --split unseen --seed 510000 --trials "$TRIALS"
  [ "$PILES" -gt 0 ] && run clutter-6-unseen --scene clutter --split unseen --objects 6 --seed 530000 --trials "$PILES"
  return 0
}

for net in $NETS; do
  for train in $LABELS; do
    w="$WEIGHTS/labels-$train/$net.bpk"
    mkdir -p "$WEIGHTS/labels-$train"
    sets=(); for k in $(seq 1 "$SETS"); do sets+=(--data "$DATA/$train/$(seen "$k")"); done
    "$SIM" train --net "$net" "${sets[@]}" --batch "$BATCH" --seed "$SEED" --max-val "$MAX_VAL" \
      --epochs "$EPOCHS" --lr-schedule "$SCHEDULE" ${EMA:+--ema "$EMA"} --width-weight "$WIDTH_WEIGHT" --width-loss "$WIDTH_LOSS" ${STEPS:+--steps-per-epoch "$STEPS"} --crop "$CROP" --out "$w" 2>&1 | tee -a "$OUT/train-$net-$train.log"
    cp "$w.ckpt/state.json" "$OUT/train-state-$net-$train.json"
    trials "$net" "$train"
  done
done

# Scores: the development images (the training set's own held-out images, image-wise, seen tools:
# for choosing settings without touching the test set) and the unseen tools' test set against
# each labelling, with each set of test-time views.
SIM="$SIM" DATA="$DATA" VIEWS="$VIEWS" DEV=all "$(dirname "$0")/rescore-labels.sh" "$OUT"
for k in $(seq 1 "$FRESH"); do
  set=$(fresh "$k")
  SIM="$SIM" DATA="$DATA" VIEWS="$VIEWS" DEV=none TEST="single-unseen-$set" TAG="-$set" "$(dirname "$0")/rescore-labels.sh" "$OUT"
done

# The study's description, with this run's nets and whatever it changed from the default recipe.
sched=""; [ "$SCHEDULE" != constant ] && sched=", a $SCHEDULE learning-rate schedule"
width_text=""; [ "$WIDTH_WEIGHT" != 1 ] && width_text=", the width map's error weighted $WIDTH_WEIGHT×"
width_map="the width map's error"
[ "$WIDTH_LOSS" = grasps ] && width_text="${width_text:-, $width_map}${width_text:+ and} averaged over the labelled grasp pixels only"
ema_text=""; [ -n "$EMA" ] && ema_text=" of the weights' moving average (EMA, decay $EMA per step)"
sets_text=""; [ "$SETS" -gt 1 ] && sets_text=", $SETS sets of $COUNT images, each from its own scenes"
nets_json=$(printf '"%s", ' $NETS); nets_json=${nets_json%, }
sed -e "s/seed 1, 12 epochs,/seed $SEED, $EPOCHS epochs$sched$width_text,/" -e "s/the best-validating epoch/the best-validating epoch$ema_text/" -e "s/on the first 100 held-out images/on the first $MAX_VAL held-out images/" -e "s/seen single-tool set (d435 depth)/seen single-tool set (d435 depth$sets_text)/" \
  -e "s/\"nets\": \[[^]]*\]/\"nets\": [$nets_json]/" benchmarks/studies/labels.json > "$OUT/study.json"
"$SIM" report --markdown-table "$OUT"
