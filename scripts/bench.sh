#!/usr/bin/env bash
# Runs every benchmark program (build/bin/lumiflow-bench-*) and records the run in the history.
#   scripts/bench.sh [--repetitions N] [--no-history | --history DIR] [--bin DIR] [benchmark options...]
#     e.g. scripts/bench.sh --benchmark_filter=Frame
# Each program runs its benchmarks N times (default 3), the repetitions of all its benchmarks
# interleaved in random order, so that a slow stretch of the machine spreads over them, and
# writes Google Benchmark JSON with every repetition to bench/results/<program>.json. The run
# is then stored as one compact record (median, min, max per benchmark, speed-ups, deterministic
# counters; commit, compiler, machine, load before and after) in
# bench/history/<machine>/<time>-<commit>.json (scripts/bench_history.py; commit it). Options:
#   --no-history   keep the results in bench/results/ only (record.json there)
#   --history DIR  record in DIR/<machine>/ instead of bench/history/<machine>/
#   --bin DIR      run the programs in DIR, without building (default: build build/bin)
# Compare the run with the history: scripts/bench-compare.sh; two revisions: scripts/bench-ab.sh.
# The whole suite should take 7 to 9 minutes on the 2-core development machine (an estimate from
# the benchmarks' times; each record keeps the seconds each program took).
set -euo pipefail
cd "$(dirname "$0")/.."
reps=3 history=bench/history bin=
while (($#)); do
  case $1 in
    --repetitions) reps=${2:?--repetitions needs a number}; shift 2 ;;
    --no-history) history=; shift ;;
    --history) history=${2:?--history needs a directory}; shift 2 ;;
    --bin) bin=${2:?--bin needs a directory}; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
done
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "error: --repetitions needs a positive integer, not '$reps'" >&2; exit 2; }
if [[ -z $bin ]]; then
  ./scripts/build.sh --target lumiflow-benchmarks
  bin=build/bin
fi
shopt -s nullglob
programs=("$bin"/lumiflow-bench-*)
((${#programs[@]})) || { echo "error: no lumiflow-bench-* program in $bin" >&2; exit 2; }
mkdir -p bench/results
rm -f bench/results/*.json bench/results/seconds.txt
options=(--benchmark_repetitions="$reps" --benchmark_enable_random_interleaving=true
         --benchmark_display_aggregates_only=true "$@")
/usr/bin/python3 scripts/bench_history.py begin bench/results -- "${options[@]}"
for b in "${programs[@]}"; do
  name=$(basename "$b")
  echo "== $name" >&2
  start=$SECONDS
  "$b" --benchmark_out="bench/results/$name.json" --benchmark_out_format=json "${options[@]}"
  echo "$name $((SECONDS - start))" >> bench/results/seconds.txt
done
/usr/bin/python3 scripts/bench_history.py finish bench/results ${history:+--history "$history"}
