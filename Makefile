# Thin wrapper: every target installs what is missing and builds first.
PRESET ?= release
BUILD  := build/$(PRESET)
RARL   := $(BUILD)/src/cli/rarl

.PHONY: all setup configure build test demo bench clean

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

clean:
	rm -rf build
