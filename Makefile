# graspsim: `make run` and `make test` work from a fresh Debian 12 machine.
# Build outputs go to a fixed directory outside the clone so warm runs reuse them.
export CARGO_TARGET_DIR ?= $(HOME)/.cache/graspsim-target
# Which checkout built graspsim last in that shared directory (see build.rs).
export GRASPSIM_CHECKOUT := $(CURDIR)
CARGO ?= cargo
SIM := $(CARGO_TARGET_DIR)/release/sim
OUT ?= out

.PHONY: deps build run test test-wgpu bench bench-peer clean

deps:
	@./scripts/deps.sh

build: deps
	$(CARGO) build --release --bin sim

SEED ?= 3
# The grasp net `make run` uses, with its shipped weights (weights/$(NET).bpk).
NET ?= hggcnn-s

run: build
	rm -rf $(OUT)/frames && mkdir -p $(OUT)/frames
	$(SIM) render --scene clutter --seed $(SEED) --out $(OUT)/clutter
	$(SIM) run --scene clutter --seed $(SEED) --grasp $(NET) --weights weights/$(NET).bpk --frames $(OUT)/frames --save $(OUT)/trial.json --video $(OUT)/trial.gif
	@echo "wrist camera at the start: $(OUT)/clutter/{rgb.png,depth.png,depth_vis.png,camera.json}"
	@echo "one picture per control step (depth, $(NET) quality map, chosen grasp): $(OUT)/frames/"
	@echo "trial result: $(OUT)/trial.json"
	@echo "video of the trial (overview camera, wrist view inset, outcomes): $(OUT)/trial.gif"

test: deps
	$(CARGO) test --release

# wgpu on Mesa's software Vulkan (lavapipe) when there is no GPU; a cold build takes ~40 min.
test-wgpu:
	@./scripts/deps.sh --wgpu
	XDG_RUNTIME_DIR=$$(mktemp -d) $(CARGO) test --release --features wgpu --test nets_backend

bench: build
	$(SIM) bench
	$(CARGO) bench --bench core

# Every net's forward against ONNX Runtime on its own export (makes .venv-peer on first use).
bench-peer: build
	./benches/compare_peer.sh

clean:
	rm -rf $(OUT)

# The benchmark (benchmarks/standard.json, docs/benchmark.md) on its test seeds for the
# shipped nets and the oracle, resumable, into results/standard/; the verified oracle (its own
# sweep: a results file holds one sweep) into results/standard-verified/; then the tables.
JOBS ?= 2
BENCH_NETS ?= oracle,hggcnn-s,ggcnn,ggcnn2

.PHONY: benchmark tables
benchmark: build
	$(SIM) benchmark --suite standard --grasp $(BENCH_NETS) --jobs $(JOBS) --out results/standard
	$(SIM) benchmark --suite standard --grasp oracle-verified --jobs $(JOBS) --out results/standard-verified
	$(SIM) tables

# Rewrite the README's and docs' `<!-- table: … -->` blocks from the committed results.
tables: build
	$(SIM) tables
