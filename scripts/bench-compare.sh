#!/usr/bin/env bash
# Compares bench/results/ with this machine's stored baseline:
#  - deterministic counters (iterations, rays, neighbour pairs: any counter that does not
#    end in a rate) must be equal, or the comparison fails;
#  - times are reported by Google Benchmark's compare.py, with the repetitions' noise.
#   scripts/bench-compare.sh [baseline-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-bench/baselines/$(scripts/machine-id.sh)}
[[ -d $base ]] || { echo "error: no baseline in $base (run scripts/bench.sh --save-baseline first)" >&2; exit 2; }
status=0
for new in bench/results/*.json; do
  old=$base/$(basename "$new")
  [[ -f $old ]] || { echo "warning: no baseline for $(basename "$new")" >&2; continue; }
  echo "== $(basename "$new" .json)"
  /usr/bin/python3 /usr/share/benchmark/compare.py benchmarks "$old" "$new" || true
  /usr/bin/python3 scripts/bench_counters.py "$old" "$new" || status=1
done
exit $status
