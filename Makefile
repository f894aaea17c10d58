# The two commands a user needs are `make demo` and `make test`; both install what is missing.
BUILD ?= build
PY := .venv/bin/python
JOBS ?= $(shell nproc)

.PHONY: deps configure build test demo bench clean

deps:
	@scripts/install_deps.sh

configure: deps
	@if [ ! -f $(BUILD)/build.ninja ]; then \
	  cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	    -DKCBP_MUJOCO_DIR="$$($(PY) -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))')" \
	    $(CMAKE_ARGS); fi

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	scripts/demo.sh $(BUILD)

bench: build
	scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) out
