"""The inference peer: ONNX Runtime (CPU) running graspsim's own nets, exported op for op by
`sim nets --export NET --seeded 1`, so both runtimes compute the same graph with the same
weights. Times the median forward at batch 1 for each thread count and writes the medians
as JSON for `cargo bench --bench nets -- --peer FILE`, which prints our time over the peer's.

    python benches/peer_onnxruntime.py --out PEER.json [--threads 1,2] [--runs 15] NET.onnx...
"""
import argparse
import json
import os
import statistics
import time

import numpy as np
import onnxruntime as ort


def median_ms(session, feed, runs):
    for _ in range(3):
        session.run(None, feed)
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        session.run(None, feed)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("models", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument("--threads", default="1,2")
    p.add_argument("--runs", type=int, default=15)
    a = p.parse_args()
    threads = [int(t) for t in a.threads.split(",")]
    results = {}
    print(f"onnxruntime {ort.__version__}, providers {ort.get_available_providers()}")
    print("| net | threads | ONNX Runtime ms/forward |")
    print("|---|---|---|")
    for path in a.models:
        name = os.path.splitext(os.path.basename(path))[0]
        results[name] = {}
        for th in threads:
            opts = ort.SessionOptions()
            opts.intra_op_num_threads = th
            opts.inter_op_num_threads = 1
            opts.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
            s = ort.InferenceSession(path, opts, providers=["CPUExecutionProvider"])
            inp = s.get_inputs()[0]
            rng = np.random.default_rng(0)
            x = (rng.standard_normal(inp.shape) * 0.2).astype(np.float32)
            ms = median_ms(s, {inp.name: x}, a.runs)
            results[name][str(th)] = ms
            print(f"| {name} | {th} | {ms:.1f} |", flush=True)
    with open(a.out, "w") as f:
        json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
