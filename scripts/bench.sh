#!/usr/bin/env bash
# make bench: every benchmark, each printing ratios against a baseline measured in the same run.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mkdir -p out
for b in kcbp_bench_build kcbp_bench_collide kcbp_bench_gl kcbp_bench_sim; do
  if [ -x "$build/bin/$b" ]; then
    echo "== $b"
    "$build/bin/$b" | tee "out/$b.md"
  fi
done
