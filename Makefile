# The two commands of the README. Each installs what is missing, configures and builds.
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
JOBS ?= $(shell nproc)
DEMO_DIR ?= out/demo
FUZZ_SECONDS ?= 15

.PHONY: demo test check check-sanitize build build-cli build-python build-sanitize fuzz deps clean bench

deps:
	@tools/install-deps.sh

# Ninja keeps both cores busy across targets (make's recursion idles one at target boundaries);
# Release here is -O3 with assertions on (CMakeLists.txt)
$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# the explora command alone (what the demo needs; no tests, no benchmarks)
build-cli: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target explora

# the Python module alone, in build/python (docs/python.md): PYTHONPATH=build/python python3
build-python: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target explora_python explora

# the main job: a small comparison on the bundled `small` scenario, recorded in out/demo/demo.db
demo: build-cli
	@tools/demo.sh $(BUILD)/cli/explora $(DEMO_DIR)

# the gate (.ci/run): both suites. First the g++ Release build that the demo, the benchmarks and
# docs/results.md use, with its tests; then the whole suite built with clang, ASan and UBSan,
# then every fuzz target for FUZZ_SECONDS (docs/reliability.md)
test: check check-sanitize fuzz

# the same suite on the optimised g++ build that the demo and the benchmarks use
check: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# -O1 keeps ASan fast enough; line tables are all its reports need
$(SANITIZE_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
	  "-DCMAKE_C_FLAGS_DEBUG=-O1 -gline-tables-only" "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" \
	  -DEXPLORA_SANITIZE=ON -DEXPLORA_FUZZ=ON -DEXPLORA_BUILD_BENCH=OFF

build-sanitize: deps $(SANITIZE_BUILD)/CMakeCache.txt
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)

# any sanitizer report aborts its test; leaks are reported too (LeakSanitizer), but for the ones
# of system libraries listed in tools/sanitizers/lsan.supp
check-sanitize: build-sanitize
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tools/sanitizers/lsan.supp UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

fuzz: build-sanitize
	LSAN_OPTIONS=suppressions=$(CURDIR)/tools/sanitizers/lsan.supp tools/fuzz.sh $(SANITIZE_BUILD) $(FUZZ_SECONDS)

bench: build
	$(BUILD)/bench/trial_bench

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) out
