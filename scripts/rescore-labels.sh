#!/usr/bin/env bash
# Scores runs of issue 19's label study (scripts/reproduce-labels.sh, which calls this after
# training) on the current test sets, without training: each run's weights (where its training log says it wrote them) scored
# object-wise on DATA/LABELS/single-unseen for both labellings, and on the development images,
# with each set of test-time views. For when the test sets are remade (session 31 remade them
# without the blank views below the d435's minimum range).
#
# Usage: scripts/rescore-labels.sh RUN_DIR...   then `make tables`
# Environment: DATA=data/labels, VIEWS="one dihedral", DEV=missing (score the development images
# only where a run has no such score yet; `all` re-scores them too), TEST=single-unseen (the test
# set under DATA/LABELS/), TAG (default: empty for single-unseen, else -TEST): scores go to
# eval-object-RUN-on-LABELSTAG[-VIEWS].json, so another set's sit beside the standard set's;
# DEV=none skips the development images.
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
DATA=${DATA:-data/labels}
VIEWS=${VIEWS:-one dihedral}
DEV=${DEV:-missing}
TEST=${TEST:-single-unseen}
default_tag=""; [ "$TEST" != single-unseen ] && default_tag="-$TEST"
name=${TAG-$default_tag}
[ $# -gt 0 ] || { echo "usage: scripts/rescore-labels.sh RUN_DIR..." >&2; exit 2; }
for dir in "$@"; do
  for state in "$dir"/train-state-*.json; do
    [ -f "$state" ] || continue
    run=${state#"$dir"/train-state-}; run=${run%.json}   # NET-TRAIN
    net=${run%-*}; train=${run##*-}
    log="$dir/train-$run.log"
    w=$(grep -o 'wrote [^ ]*\.bpk' "$log" | tail -1 | cut -d' ' -f2 || true)
    if [ -z "$w" ] || [ ! -f "$w" ]; then
      echo "$dir: $run: no weights (${w:-none named in $log}); left as it was" >&2
      continue
    fi
    # The weights must still be this run's: their checkpoint's state is the one it recorded.
    if ! cmp -s "$w.ckpt/state.json" "$state"; then
      echo "$dir: $run: $w is another run's now (its checkpoint differs from $state); left as it was" >&2
      continue
    fi
    for views in $VIEWS; do
      tail=""; [ "$views" != one ] && tail="-$views"
      dev="$dir/eval-dev-$run$tail.json"
      if [ "$DEV" = all ] || { [ "$DEV" != none ] && [ ! -f "$dev" ]; }; then
        "$SIM" eval --net "$net" --weights "$w" --views "$views" --data "$DATA/$train/single-seen" --split image --json > "$dev"
      fi
      for test in oracle verified; do
        [ -f "$DATA/$test/$TEST/index.json" ] || continue
        "$SIM" eval --net "$net" --weights "$w" --views "$views" --data "$DATA/$test/$TEST" --split object --json \
          > "$dir/eval-object-$run-on-$test$name$tail.json"
      done
    done
    echo "$dir: $run re-scored ($w)"
  done
done
