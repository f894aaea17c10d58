#!/usr/bin/env bash
# make bench: every benchmark, each printing ratios against a baseline measured in the same run.
# Output also lands in out/<benchmark>.md. FCL (python-fcl, a benchmark-only dependency) is
# installed into .venv here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mkdir -p out
export KCBP_MODELS=$PWD/models KCBP_PLUGIN_DIR=$PWD/$build/lib
for b in kcbp_bench_build kcbp_bench_collide kcbp_bench_gl kcbp_bench_scenes; do
  if [ -x "$build/bin/$b" ]; then
    echo "== $b"
    "$build/bin/$b" | tee "out/$b.md"
  fi
done
if [ -f out/bench_collide/results.json ]; then
  .venv/bin/python -c "import fcl" 2>/dev/null || .venv/bin/python -m pip install -q python-fcl
  echo "== FCL OBBRSS on the same meshes and poses"
  .venv/bin/python kcbp_core/bench/fcl_compare.py out/bench_collide | tee out/fcl_compare.md
fi
if [ -f out/bench_collide/results.json ]; then
  echo "== the deepest contacts against the translation that parts the meshes (resting poses)"
  .venv/bin/python kcbp_core/bench/parting_check.py out/bench_collide --save out/parting_check.json | tee out/parting_check.md
fi
