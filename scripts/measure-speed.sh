#!/usr/bin/env bash
# Issue 15's closed-loop speed, one command: the per-step budget (p50 / p95 / max of render, net,
# placement, control and physics) with the shipped `hggcnn-s` on one core, and trials per hour on
# two cores, each scenario on the benchmark's unseen test seeds. Run it with nothing else on the
# machine; the numbers are the machine's, so compare only runs made on the same one.
#
# Usage: scripts/measure-speed.sh [OUT_DIR]   (default results/speed/latest)
# Environment: NET=hggcnn-s SINGLE=12 PILES12=1 (one-core trials); TSINGLE=30 TPILES6=6 TPILES12=2
# (two-core throughput trials).
set -euo pipefail
SIM=${SIM:-${CARGO_TARGET_DIR:-$HOME/.cache/graspsim-target}/release/sim}
OUT=${1:-results/speed/latest}
NET=${NET:-hggcnn-s}
SINGLE=${SINGLE:-12}
PILES12=${PILES12:-1}
TSINGLE=${TSINGLE:-30}
TPILES6=${TPILES6:-6}
TPILES12=${TPILES12:-2}
mkdir -p "$OUT"

batch() { "$SIM" batch --grasp "$NET" --quiet "$@"; }
single() { echo --scene single --split unseen --seed 510000 --trials "$1"; }
clutter() { echo --scene clutter --split unseen --objects "$1" --seed "$2" --trials "$3"; }

# One core, one thread: where a control step's time goes.
one_core() { taskset -c 0 env RAYON_NUM_THREADS=1 "$SIM" batch --grasp "$NET" --quiet --jobs 1 "$@"; }
one_core $(single "$SINGLE") --out "$OUT/single-unseen-1core.jsonl"
one_core $(clutter 12 540000 "$PILES12") --out "$OUT/clutter-12-unseen-1core.jsonl"

# Two cores: the whole command's wall time, as a user sees it.
printf 'scenario\ttrials\twall_s\ttrials_per_hour\n' > "$OUT/throughput.tsv"
timed() {
  local name=$1 n=$2; shift 2
  local t0 t1
  t0=$(date +%s.%N)
  batch --jobs 2 "$@" --out "$OUT/$name-2cores.jsonl"
  t1=$(date +%s.%N)
  awk -v s="$name" -v n="$n" -v a="$t0" -v b="$t1" 'BEGIN { printf "%s\t%d\t%.1f\t%.0f\n", s, n, b - a, n * 3600 / (b - a) }' >> "$OUT/throughput.tsv"
}
timed single-unseen "$TSINGLE" $(single "$TSINGLE")
timed clutter-6-unseen "$TPILES6" $(clutter 6 530000 "$TPILES6")
timed clutter-12-unseen "$TPILES12" $(clutter 12 540000 "$TPILES12")

nproc > "$OUT/machine.txt"; grep -m1 "model name" /proc/cpuinfo >> "$OUT/machine.txt" || true
cat "$OUT/throughput.tsv"
"$SIM" report "$OUT/single-unseen-1core.jsonl" "$OUT/clutter-12-unseen-1core.jsonl" --out "$OUT/step-budget"
