#!/usr/bin/env bash
# Runs every benchmark program and writes Google Benchmark JSON to bench/results/.
#   scripts/bench.sh [--save-baseline] [extra benchmark options, e.g. --benchmark_filter=Whitted]
# --save-baseline also stores the results as this machine's baseline
# (bench/baselines/<machine>/), the reference of scripts/bench-compare.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
save=0
if [[ ${1:-} == --save-baseline ]]; then save=1; shift; fi
./scripts/build.sh
mkdir -p bench/results
for b in build/bin/lumiflow-bench-*; do
  name=$(basename "$b")
  echo "== $name" >&2
  "$b" --benchmark_out="bench/results/$name.json" --benchmark_out_format=json \
       --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true \
       --benchmark_report_aggregates_only=true "$@"
done
if ((save)); then
  dir=bench/baselines/$(scripts/machine-id.sh)
  mkdir -p "$dir"
  cp bench/results/*.json "$dir/"
  echo "baseline saved in $dir" >&2
fi
