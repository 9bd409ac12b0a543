# Thin wrapper: every target installs what is missing and builds first.
PRESET ?= release
BUILD  := build/$(PRESET)
RARL   := $(BUILD)/src/cli/rarl

.PHONY: all setup configure build test demo bench bench-serve bench-python bench-distributed fuzz clean

all: build

setup:
	@bash scripts/setup.sh

configure: setup
	@[ -f $(BUILD)/build.ninja ] || cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET)

test: build
	@ctest --preset $(PRESET)

demo: build
	@bash scripts/demo.sh $(RARL)

# OPENBLAS_* are unset for benchmarks only (see README, "Benchmarks").
bench: build
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE $(BUILD)/bench/bench_game --benchmark_min_time=0.3 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE $(BUILD)/bench/bench_assembly --benchmark_min_time=0.3 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE $(BUILD)/bench/bench_nominal 10
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE $(BUILD)/bench/bench_train
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE $(BUILD)/bench/bench_graph
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE bash scripts/bench_serve.sh $(BUILD)
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE PYTHONPATH=$(BUILD)/python /usr/bin/python3 bench/bench_python.py
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE bash scripts/bench_distributed.sh $(BUILD) 5

# Distributed training alone: 1 rank against 2, on the grid and on a graph policy across products.
bench-distributed: build
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE bash scripts/bench_distributed.sh $(BUILD) 5

# The Python module alone: VecGame and the PettingZoo env from Python.
bench-python: build
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE PYTHONPATH=$(BUILD)/python /usr/bin/python3 bench/bench_python.py

# The service alone: latency of next at 2,000 requests/s and decisions/s through /v1/decide.
bench-serve: build
	@env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE bash scripts/bench_serve.sh $(BUILD)

# The libFuzzer targets (clang, sanitizers), FUZZ_RUNS inputs each; new inputs kept in build/fuzz.
FUZZ_RUNS ?= 1000000
fuzz: setup
	@cmake --preset fuzz >/dev/null && cmake --build --preset fuzz
	@mkdir -p build/fuzz/corpus/task build/fuzz/corpus/request
	@build/fuzz/fuzz/fuzz_task_file -runs=$(FUZZ_RUNS) -max_len=4096 -timeout=10 build/fuzz/corpus/task fuzz/corpus/task
	@LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp build/fuzz/fuzz/fuzz_request -runs=$(FUZZ_RUNS) -max_len=8192 \
	  -timeout=10 -dict=fuzz/request.dict build/fuzz/corpus/request fuzz/corpus/request

clean:
	rm -rf build
