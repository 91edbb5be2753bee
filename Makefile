# Orthoset: the two commands of the README.
#   make demo   installs what is missing, builds, runs the main job on the built-in demo case
#   make test   installs what is missing, builds, runs the whole test suite through CTest
# Also: make build (binaries only), make bench (benchmarks with peer libraries), make fuzz,
#       make asan (sanitizer build + tests), make format / make format-check.
SHELL := /bin/bash
JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 60
DEMO_OUT ?= $(CURDIR)/demo-output

.PHONY: all deps build demo test asan bench bench-deps fuzz format format-check clean

all: build

deps:
	@bash scripts/install-deps.sh core

build/release/build.ninja: CMakeLists.txt CMakePresets.json
	cmake --preset release

build: deps build/release/build.ninja
	cmake --build --preset release -j $(JOBS)

demo: build
	@bash scripts/demo.sh build/release/src/cli/orthoset "$(DEMO_OUT)"

test: build
	ctest --preset release

asan: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

bench-deps:
	@bash scripts/install-deps.sh bench

bench: bench-deps
	cmake --preset bench
	cmake --build --preset bench -j $(JOBS)
	@bash scripts/run-benchmarks.sh build/bench/bench

fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz -j $(JOBS) --target fuzzers
	@bash scripts/run-fuzzers.sh build/fuzz/fuzz $(FUZZ_SECONDS)

format: build/release/build.ninja
	cmake --build --preset release --target format

format-check: build/release/build.ninja
	cmake --build --preset release --target format-check

clean:
	rm -rf build
