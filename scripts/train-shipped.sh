#!/usr/bin/env bash
# How the shipped weights in weights/ were made (on 2 CPU cores): datasets, then training.
# Usage: scripts/train-shipped.sh [DATA_DIR]   (default: data/)
# WEIGHTS=DIR writes the weights (and their checkpoints) there instead of weights/.
# The shipped weights were trained on the default d435 sensor's images (SENSOR=d435, the default
# here; labels stay exact). SENSOR=ideal makes the same scenes in exact depth, which the previous
# weights were trained on.
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
DATA=${1:-data}
SENSOR=${SENSOR:-d435}
WEIGHTS=${WEIGHTS:-weights}
mkdir -p "$DATA" "$WEIGHTS"
gen() { [ -f "$DATA/$1/index.json" ] || "$SIM" dataset "${@:2}" --sensor "$SENSOR" --out "$DATA/$1"; }
gen single-seen    --scene single  --count 2400 --views 4 --seed 1000000
gen clutter-seen   --scene clutter --count 900  --views 6 --seed 3000000
gen single-unseen  --scene single  --count 400  --views 4 --seed 2000000 --split unseen
gen clutter-unseen --scene clutter --count 150  --views 6 --seed 4000000 --split unseen
train() {
  local net=$1; shift
  "$SIM" train --net "$net" --data "$DATA/single-seen" --data "$DATA/clutter-seen" \
    --batch 8 --seed 1 --max-val 100 --out "$WEIGHTS/$net.bpk" "$@"
}
# Constant learning rate 1e-3, then the last epoch(s) at 2e-4 (a resumed run may lower the rate).
train hggcnn-s --epochs 15 --crop 192
train hggcnn-s --epochs 17 --crop 192 --lr 2e-4
train ggcnn    --epochs 5  --crop 192
train ggcnn    --epochs 6  --crop 192 --lr 2e-4
train ggcnn2   --epochs 4  --crop 120
train ggcnn2   --epochs 5  --crop 120 --lr 2e-4
