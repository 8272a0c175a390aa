#!/usr/bin/env bash
# Issue 19's retractor probe, on development seeds only: every seed in 0..LAST whose unseen single
# tool is the Army-Navy retractor (retractor_u01), run closed loop (d435, pad fit) with one
# network's weights; one line per trial: seed, success, failure reason, the executed grasp.
#
# Usage: scripts/dev-retractor.sh WEIGHTS.bpk > OUT.jsonl
# Environment: NET=hggcnn-s  LAST=400  TOOL=retractor_u01
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
WEIGHTS=${1:?usage: scripts/dev-retractor.sh WEIGHTS.bpk > OUT.jsonl}
NET=${NET:-hggcnn-s}
LAST=${LAST:-400}
TOOL=${TOOL:-retractor_u01}
[ -f "$WEIGHTS" ] || { echo "dev-retractor: no weights file '$WEIGHTS'" >&2; exit 2; }
for s in $(seq 0 "$LAST"); do
  t=$("$SIM" scene --scene single --split unseen --seed "$s" --json | jq -r '.objects[0].tool')
  [ "$t" = "$TOOL" ] || continue
  "$SIM" run --scene single --split unseen --seed "$s" --grasp "$NET" --weights "$WEIGHTS" --json 2>/dev/null |
    jq -c --arg s "$s" '{seed: ($s | tonumber), ok: .attempts[0].success, r: .attempts[0].reason, g: .attempts[0].grasp}'
done
