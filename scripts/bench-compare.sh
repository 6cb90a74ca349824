#!/usr/bin/env bash
# Compares the latest run (bench/results/, written by scripts/bench.sh) with this machine's
# history (bench/history/<machine>/, its latest record before that run):
#   scripts/bench-compare.sh [--flag F] [--changed-only] [history-dir]
#  - deterministic counters (iterations, rays, neighbour pairs, BVH node tests per ray: the
#    work done) must be equal, or the comparison fails (exit 1);
#  - times, speed-ups (t1/tN) and ratio counters are printed with the spread (median
#    [min-max] of the repetitions) of both runs, and changes beyond F (default 0.10) whose
#    ranges do not overlap are flagged. Runs hours apart also differ by the machine's drift:
#    a flag says where to look, and only an A/B run (scripts/bench-ab.sh) decides.
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
while (($#)); do
  case $1 in
    --flag) args+=(--flag "${2:?--flag needs a fraction}"); shift 2 ;;
    --changed-only) args+=(--changed-only); shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "error: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
history=${1:-bench/history/$(scripts/machine-id.sh)}
[[ -f bench/results/record.json ]] || { echo "error: no run in bench/results/ (run scripts/bench.sh first)" >&2; exit 2; }
[[ -d $history ]] || { echo "error: no history in $history (scripts/bench.sh records one run there)" >&2; exit 2; }
exec /usr/bin/python3 scripts/bench_counters.py "${args[@]}" --history "$history" bench/results
