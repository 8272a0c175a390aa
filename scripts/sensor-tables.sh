#!/usr/bin/env bash
# The sensor comparison behind README's "Sensor" table: 100 unseen single tools (test seeds
# 510000-510099 of benchmarks/standard.json's single-unseen) and 10 clutter scenes of 6 unseen
# tools (530000-530009, clutter-6-unseen) under the ideal and the d435 sensor. Resumable.
set -euo pipefail
cd "$(dirname "$0")/.."
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
JOBS=${JOBS:-2}
NETS=${NETS:-oracle,hggcnn-s,ggcnn,ggcnn2}
CLUTTER_NETS=${CLUTTER_NETS:-oracle,hggcnn-s}
mkdir -p results/sensor
for sensor in d435 ideal; do
  "$SIM" batch --scene single --split unseen --trials 100 --seed 510000 --grasp "$NETS" --sensor "$sensor" \
    --jobs "$JOBS" --quiet --out "results/sensor/single-unseen-$sensor.jsonl" > /dev/null
done
for sensor in d435 ideal; do
  "$SIM" batch --scene clutter --split unseen --objects 6 --trials 10 --seed 530000 --grasp "$CLUTTER_NETS" \
    --sensor "$sensor" --jobs "$JOBS" --quiet --out "results/sensor/clutter-6-unseen-$sensor.jsonl" > /dev/null
done
"$SIM" report results/sensor/*.jsonl --out results/sensor/report
