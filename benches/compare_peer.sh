#!/usr/bin/env bash
# Runs the ONNX Runtime peer (shared/bench/peer_ggcnn_onnx.py) and the Burn benchmark back to
# back on this machine, so both numbers come from the same run. Needs a venv with
# onnx, onnxruntime and numpy:  python3 -m venv /work/venv-peer && /work/venv-peer/bin/pip install onnx onnxruntime numpy
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PEER_PYTHON:-/work/venv-peer/bin/python}
PEER=${PEER_SCRIPT:-../shared/bench/peer_ggcnn_onnx.py}
[ -f "$PEER" ] || PEER=/work/shared/bench/peer_ggcnn_onnx.py
echo "## peer: ONNX Runtime (CPU)"; uptime
"$PY" "$PEER"
echo "## graspsim: Burn flex"; uptime
cargo bench --bench nets -- "$@"
uptime
