#!/usr/bin/env bash
# Every registered net's forward in ONNX Runtime (benches/peer_onnxruntime.py, on our own ONNX
# export of the same net and weights) and in graspsim, in one invocation, with the ratio
# graspsim / ONNX Runtime per net and thread count. Extra arguments go to the Burn bench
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
# Net by net, the peer then ours, so the two numbers of a ratio are taken seconds apart (this
# machine's speed drifts by up to 1.8x over minutes).
"$VENV/bin/python" -c 'import onnxruntime as o; print("onnxruntime", o.__version__)'
echo "peer rows: | net | threads | ONNX Runtime ms |; ours: | net | backend | path | threads | ms (wall) | CPU ms | GMAC | GFLOP/s | ORT ms | ours / ORT |"
for net in ${NETS//,/ }; do
  cargo run -q --release --bin sim -- nets --export "$net" --seeded 1 --out "$DIR/$net.onnx" > /dev/null
  echo "## $net"; uptime
  "$VENV/bin/python" benches/peer_onnxruntime.py --out "$DIR/$net.json" --threads "${THREADS:-1,2}" "$DIR/$net.onnx" | grep '^| [a-z]' | grep -v '^| net '
  cargo bench -q --bench nets -- --nets "$net" --peer "$DIR/$net.json" "$@" | grep '^| [a-z]' | grep -v '^| net '
done
uptime
