#!/usr/bin/env bash
# Times `lumiflow run --jobs 1` against `--jobs 2` on quick sweeps: in each round both run once,
# in alternating order (1 2, 2 1, ...), each on a fresh store; prints every round, then each
# setting's median and min-max wall time, the speed-up (the median of the rounds' ratios, with
# their min-max), the sum of the cases' own wall times (manifest.json) and the load average
# before and after. Run it on an idle machine: other processes make both numbers noise.
#   scripts/bench-jobs.sh [ROUNDS (default 5)] [SPEC...] [-- extra `lumiflow run` options]
#   e.g. scripts/bench-jobs.sh                                (the quick stability sweep, 5 rounds)
#        scripts/bench-jobs.sh 3 experiments/sph experiments/euler/projection_solvers.json
#        scripts/bench-jobs.sh 5 experiments/sph/stability.json -- --threads 1
#   LUMIFLOW_BIN=path times that binary instead of build/bin/lumiflow (which is built first, unless
#   the build lock is held: under `flock /tmp/lumiflow-build.lock scripts/bench-jobs.sh`, as
#   timings should run, the binary is timed as it was last built).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=5
if [[ ${1:-} =~ ^[0-9]+$ ]]; then
  rounds=$1
  shift
fi
((rounds >= 1)) || { echo "error: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
specs=() extra=()
while (($#)); do
  if [[ $1 == -- ]]; then
    shift
    extra=("$@")
    break
  fi
  specs+=("$1")
  shift
done
((${#specs[@]})) || specs=(experiments/sph/stability.json)
bin=${LUMIFLOW_BIN:-}
if [[ -z $bin ]]; then
  bin=build/bin/lumiflow
  # A build inside `flock /tmp/lumiflow-build.lock ...` would wait for that very lock for ever.
  if flock -n /tmp/lumiflow-build.lock true; then
    ./scripts/build.sh --target lumiflow >/dev/null
  else
    echo "note: the build lock is held (by this measurement's flock, or by a build): timing $bin as it is" >&2
  fi
fi
"$bin" validate "${specs[@]}" --scale quick >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Runs the sweep with --jobs $1 on a fresh store; appends "jobs seconds case_seconds" to $work/times.
time_run() {
  local jobs=$1 store="$work/store" t0 t1
  rm -rf "$store"
  t0=$(date +%s.%N)
  if ! "$bin" run "${specs[@]}" --scale quick --out "$store" --jobs "$jobs" --quiet "${extra[@]}" >"$work/log" 2>&1; then
    echo "error: lumiflow run --jobs $jobs failed:" >&2
    tail -n 20 "$work/log" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  /usr/bin/python3 - "$jobs" "$t0" "$t1" "$store" >>"$work/times" <<'EOF'
import json, pathlib, sys
jobs, t0, t1, store = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), pathlib.Path(sys.argv[4])
cases = sum(json.loads(m.read_text())["wall_seconds"] for m in store.glob("*/*/manifest.json"))
print(jobs, t1 - t0, cases)
EOF
  rm -rf "$store"
}

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
for ((round = 1; round <= rounds; ++round)); do
  if ((round % 2)); then order=(1 2); else order=(2 1); fi
  for jobs in "${order[@]}"; do time_run "$jobs"; done
  tail -n 2 "$work/times" | sort | awk -v r="$round" '{t[$1] = $2} END {printf "round %d: --jobs 1 %.3f s, --jobs 2 %.3f s, %.2fx\n", r, t[1], t[2], t[1] / t[2]}'
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

/usr/bin/python3 - "$work/times" "$load_before" "$load_after" <<'EOF'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
by_jobs = {"1": [], "2": []}
case_time = {"1": [], "2": []}
for jobs, seconds, cases in rows:
    by_jobs[jobs].append(float(seconds))
    case_time[jobs].append(float(cases))
ratios = [a / b for a, b in zip(by_jobs["1"], by_jobs["2"])]
for jobs in ("1", "2"):
    t = by_jobs[jobs]
    print(f"--jobs {jobs}: median {statistics.median(t):.3f} s (min-max {min(t):.3f}-{max(t):.3f}), "
          f"cases' own time {statistics.median(case_time[jobs]):.3f} s")
print(f"speed-up: median {statistics.median(ratios):.2f}x (min-max {min(ratios):.2f}-{max(ratios):.2f}) over {len(ratios)} rounds")
print(f"load average (1, 5, 15 min): {sys.argv[2]} before, {sys.argv[3]} after")
EOF
