#!/usr/bin/env bash
# make demo: the main job on the bundled models, written to out/ and summarised on the terminal.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mkdir -p out
echo "demo: k-CBP tightness and build speed on models/meshes (out/kcbp_build.md)"
"$build/bin/kcbp_bench_build" --quick --meshes models/meshes | tee out/kcbp_build.md | sed -n '/## Targets/,$p'
if [ -x .venv/bin/python ] && .venv/bin/python -c "import kcbp" 2>/dev/null; then
  echo "demo: scenes and the contact harness against MuJoCo (out/report.md)"
  .venv/bin/python -m kcbp.report --build "$build" --out out
fi
