# The two commands a user needs are `make demo` and `make test`; both install what is missing.
BUILD ?= build
PY := .venv/bin/python
JOBS ?= $(shell nproc)

.PHONY: deps configure build test demo bench harden clean

deps:
	@scripts/install_deps.sh

configure: deps
	@if [ ! -f $(BUILD)/build.ninja ]; then \
	  cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	    -DKCBP_MUJOCO_DIR="$$($(PY) -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))')" \
	    $(CMAKE_ARGS); fi

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The Python package, reinstalled only when its sources or the core's change (a stamp); its CMake
# build folder (python/build/) persists, so a reinstall recompiles only what changed.
PY_STAMP := $(BUILD)/python-installed.stamp
PY_SOURCES := $(shell find python/pyproject.toml python/CMakeLists.txt python/src python/kcbp kcbp_core/src kcbp_core/include kcbp_core/CMakeLists.txt -type f -not -name '*.pyc' 2>/dev/null)
$(PY_STAMP): $(PY_SOURCES)
	$(PY) -m pip install --no-build-isolation -q ./python
	@touch $@

test: build $(PY_STAMP)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	KCBP_PLUGIN=$(CURDIR)/$(BUILD)/lib/libkcbp_collision.so KCBP_REQUIRE_PLUGIN=1 $(PY) -m pytest python/tests -q

demo: build $(PY_STAMP)
	KCBP_PLUGIN=$(CURDIR)/$(BUILD)/lib/libkcbp_collision.so scripts/demo.sh $(BUILD)

bench: build $(PY_STAMP)
	scripts/bench.sh $(BUILD)

# Sanitizers and fuzzing (issue: hardening): a clang build in build-asan; FUZZ_SECONDS per target.
harden: deps
	scripts/harden.sh build-asan

clean:
	rm -rf $(BUILD) out
