#!/usr/bin/env bash
# Runs every libFuzzer target of a KCBP_FUZZ build for SECONDS each, from the committed seed
# corpus (fuzz/corpus/<target>), and fails on the first crash, leak, timeout or sanitizer report.
# A crash input lands in out/fuzz/: add it to fuzz/corpus/<target>/ as a regression once fixed.
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
seconds=${2:-60}
mkdir -p out/fuzz
status=0
for bin in "$build"/bin/fuzz_*; do
  [ -x "$bin" ] || continue
  target=${bin##*/fuzz_}
  work=$(mktemp -d)
  log=out/fuzz/$target.log
  "$bin" -seed=1 -max_total_time="$seconds" -max_len=8192 -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix=out/fuzz/"$target"- "$work" "fuzz/corpus/$target" >"$log" 2>&1
  rc=$?
  execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
  echo "fuzz $target: ${seconds}s, ${execs:-?} executions, exit $rc"
  if [ $rc -ne 0 ]; then
    status=1
    grep -E 'ERROR|runtime error|SUMMARY|Test unit written' "$log" | head -5
  fi
  rm -rf "$work"
done
exit $status
