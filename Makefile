# The two commands of the README. Each installs what is missing, configures and builds.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_DIR ?= out/demo

.PHONY: demo test build deps clean bench

deps:
	@tools/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# the main job: a small comparison on the bundled `small` scenario, recorded in out/demo/demo.db
demo: build
	@tools/demo.sh $(BUILD)/cli/explora $(DEMO_DIR)

# build and run the whole test suite
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/bench/trial_bench

clean:
	rm -rf $(BUILD) out
