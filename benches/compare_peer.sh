#!/usr/bin/env bash
# Every registered net's forward in ONNX Runtime (benches/peer_onnxruntime.py, on our own ONNX
# export of the same net and weights) and in graspsim, back to back in one invocation, with the
# ratio graspsim / ONNX Runtime per net and thread count. Extra arguments go to the Burn bench
# (e.g. --nets ggcnn,ggcnn2 --threads 1,2). The peer's venv is made inside the checkout on
# first use (.venv-peer: onnxruntime and numpy from PyPI).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${PEER_VENV:-.venv-peer}
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q onnxruntime numpy
fi
NETS=$(printf '%s\n' "$@" | awk 'prev=="--nets"{print} {prev=$0}')
[ -n "$NETS" ] || NETS=$(cargo run -q --release --bin sim -- nets --json | "$VENV/bin/python" -c 'import json,sys; print(",".join(n["name"] for n in json.load(sys.stdin)))')
THREADS=$(printf '%s\n' "$@" | awk 'prev=="--threads"{print} {prev=$0}')
DIR=out/peer-onnx
mkdir -p "$DIR"
models=()
for net in ${NETS//,/ }; do
  cargo run -q --release --bin sim -- nets --export "$net" --seeded 1 --out "$DIR/$net.onnx" > /dev/null
  models+=("$DIR/$net.onnx")
done
echo "## peer: ONNX Runtime (CPU), on graspsim's export of each net"; uptime
"$VENV/bin/python" benches/peer_onnxruntime.py --out "$DIR/peer.json" --threads "${THREADS:-1,2}" "${models[@]}"
echo "## graspsim: Burn flex"; uptime
cargo bench --bench nets -- --nets "$NETS" --peer "$DIR/peer.json" "$@"
uptime
