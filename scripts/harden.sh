#!/usr/bin/env bash
# make harden: the sanitizer build (clang, AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer
# coverage) of every C++ test, the plugin's scene smoke tests under it, then every fuzz target
# for FUZZ_SECONDS (default 60) from the committed corpus. Fails on any sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
seconds=${FUZZ_SECONDS:-60}
mujoco_dir=$(.venv/bin/python -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))')
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DKCBP_SANITIZE=address,undefined -DKCBP_FUZZ=ON -DKCBP_MUJOCO_DIR="$mujoco_dir" >/dev/null
fi
cmake --build "$build" -j "$(nproc)"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Core, GL and fuzz-replay tests with leak checking (third-party GL allocations suppressed).
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -R '^(test_|fuzz_replay_)'
# The plugin inside MuJoCo: coherence, configs, contacts, dispatch, lifecycle and manipulation scenes. LSan's
# exit-time scan is off here (it crashes on MuJoCo's worker threads); memory growth over load and
# free cycles is tested by sim_test_memory in the normal build.
ASAN_OPTIONS=detect_leaks=0 \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -R '^sim_test_(coherence|config|contacts|contact_sets|dispatch|lifecycle|manipulation)$'
scripts/fuzz.sh "$build" "$seconds"
