#!/usr/bin/env bash
# The sensor comparison behind README's "Wrist sensor" tables, on the benchmark's test seeds
# (benchmarks/standard.json): 100 unseen single tools (single-unseen, from 510000) and 10
# clutter scenes of 6 unseen tools (clutter-6-unseen, from 530000), under the ideal sensor, the
# d435, the d435 with --randomise, and the d435 with --height colour-seg, all with the default
# --hand-eye self-correct; the configs ending in -nominal are the same with --hand-eye nominal
# (the default before). Resumable: rerun to finish; CONFIGS, NETS and CLUTTER_NETS pick a part.
set -euo pipefail
cd "$(dirname "$0")/.."
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
JOBS=${JOBS:-2}
NETS=${NETS:-oracle,hggcnn-s,ggcnn,ggcnn2}
# Clutter is the expensive part: all four sources on the d435, the oracle and hggcnn-s elsewhere
# (as committed in results/sensor/).
clutter_nets() { if [ -n "${CLUTTER_NETS:-}" ]; then echo "$CLUTTER_NETS"; elif [ "$1" = d435 ] || [ "$1" = d435-nominal ]; then echo "oracle,hggcnn-s,ggcnn,ggcnn2"; else echo "oracle,hggcnn-s"; fi; }
CONFIGS=${CONFIGS:-d435 d435-randomise d435-colour-seg ideal d435-nominal d435-randomise-nominal d435-colour-seg-nominal ideal-nominal}
flags() {
  case "$1" in
    d435) echo "--sensor d435" ;;
    d435-randomise) echo "--sensor d435 --randomise" ;;
    d435-colour-seg) echo "--sensor d435 --height colour-seg" ;;
    ideal) echo "--sensor ideal" ;;
    *-nominal) echo "$(flags "${1%-nominal}") --hand-eye nominal" ;;
    *) echo "unknown config '$1'" >&2; exit 1 ;;
  esac
}
mkdir -p results/sensor
for c in $CONFIGS; do
  # shellcheck disable=SC2046
  "$SIM" batch --scene single --split unseen --trials 100 --seed 510000 --grasp "$NETS" $(flags "$c") \
    --jobs "$JOBS" --quiet --out "results/sensor/single-unseen-$c.jsonl" > /dev/null
done
if [ "${CLUTTER:-1}" = 1 ]; then
  for c in $CONFIGS; do
    # shellcheck disable=SC2046
    "$SIM" batch --scene clutter --split unseen --objects 6 --trials 10 --seed 530000 --grasp "$(clutter_nets "$c")" \
      $(flags "$c") --jobs "$JOBS" --quiet --out "results/sensor/clutter-6-unseen-$c.jsonl" > /dev/null
  done
fi
"$SIM" tables
