#!/usr/bin/env bash
# Times one case while another process keeps one core busy: the solvers must not collapse when
# a core is taken. Runs bench/loaded/plate256.json (300 steps of a 256² plume) with
# --threads 1, --threads 2 and the default (--threads 0: the cores no other process keeps busy),
# in alternating rounds (1 2 0, 1 2 0, ...), first on an idle machine, then with a busy loop
# pinned to the last CPU in a session of its own (as another user's process would be: Linux then
# shares the CPU between the sessions, not between the threads), and prints each setting's
# median and min-max over the rounds and its ratio to one thread under the same load, with the
# load average before and after each half.
#   scripts/bench-loaded.sh [ROUNDS (default 5)] [BINARY (default: build/bin/lumiflow, built first)]
# A BINARY copied from an earlier build times that build the same way, for a comparison.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-5}
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "error: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
bin=${2:-build/bin/lumiflow} spec=bench/loaded/plate256.json
if [[ $# -lt 2 ]]; then ./scripts/build.sh --target lumiflow >/dev/null; fi
[[ -x $bin ]] || { echo "error: BINARY '$bin' is not an executable file" >&2; exit 2; }
store=$(mktemp -d)
spinner=
stop_spinner() { [[ -n $spinner ]] && kill -- "-$spinner" 2>/dev/null; spinner=; }
trap 'stop_spinner; rm -rf "$store"' EXIT
last_cpu=$(($(nproc) - 1))

time_case() {  # seconds of one run with --threads $1
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" run "$spec" --out "$store" --threads "$1" --force --quiet >/dev/null 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}

measure() {  # $1: label; prints one line per setting
  declare -A times=()
  echo "$1: load average before $(cut -d' ' -f1-3 /proc/loadavg)"
  for ((r = 0; r < rounds; r++)); do
    for t in 1 2 0; do times[$t]+="$(time_case "$t") "; done
  done
  /usr/bin/python3 - "$1" "${times[1]}" "${times[2]}" "${times[0]}" <<'PY'
import statistics, sys
label, one, two, auto = sys.argv[1], *[list(map(float, s.split())) for s in sys.argv[2:]]
m1 = statistics.median(one)
for name, xs in (("--threads 1", one), ("--threads 2", two), ("default (0)", auto)):
    m = statistics.median(xs)
    print(f"{label:<22} {name:<12} median {m:7.3f} s  min-max {min(xs):.3f}-{max(xs):.3f} s  "
          f"ratio to 1 thread {m / m1:5.2f}  ({len(xs)} runs)")
PY
  echo "$1: load average after $(cut -d' ' -f1-3 /proc/loadavg)"
}

measure "idle machine"
setsid taskset -c "$last_cpu" bash -c 'while :; do :; done' &
spinner=$!
sleep 1
measure "CPU $last_cpu kept busy"
stop_spinner
