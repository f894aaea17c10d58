#!/usr/bin/env bash
# The GL benchmark on a machine with an NVIDIA (or other hardware) GPU, as one short script:
# builds the GL targets, checks that EGL reaches the GPU, runs the exactness tests on it, then
# tables 2.1 / 2.2 with EGL on the GPU (egl-device) and, for comparison in the same run, the CPU.
# Target (issue 3): gl-compute or gl-pingpong >= 5x faster than the CPU search, 1M points, k >= 26.
#   gl_search/bench/bench_gl_gpu.sh [build-dir]      (from the repository root; ~5 minutes)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-gl}
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DKCBP_BUILD_PLUGIN=OFF
fi
cmake --build "$build" -j "$(nproc)" --target kcbp_bench_gl test_gl_search test_gl_layout
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version --format=csv,noheader || echo "no nvidia-smi"
# The GL tests on the hardware device only (the software contexts are CI's job).
"$build/bin/test_gl_layout" --gtest_filter='*egl_device*'
timeout 600 "$build/bin/test_gl_search" --gtest_filter='*egl_device*'
# Tables: KCBP_GL=egl-device makes every GL backend use the device platform (hardware first).
timeout 900 "$build/bin/kcbp_bench_gl" --gl egl-device --reps 5 | tee "$build/bench_gl_gpu.txt"
echo "bench_gl_gpu: results in $build/bench_gl_gpu.txt"
