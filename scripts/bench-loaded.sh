#!/usr/bin/env bash
# Times one case while another process keeps one core busy: the solvers must not collapse when
# a core is taken. Runs a spec's single case (default bench/loaded/plate256.json, 300 steps of a
# 256² plume; bench/loaded/block2d.json is the seed's 6,400-particle SPH block) with
# --threads 1, --threads 2 and the default (--threads 0: the cores no other process keeps busy),
# in alternating rounds (1 2 0, 1 2 0, ...), first on an idle machine, then with a busy loop
# pinned to the last CPU in a session of its own (as another user's process would be: Linux then
# shares the CPU between the sessions, not between the threads), and prints each setting's
# median and min-max over the rounds and its ratio to one thread under the same load, with the
# load average before and after each half.
#   scripts/bench-loaded.sh [--spec SPEC] [ROUNDS (default 5)] [BINARY... (default: build/bin/lumiflow, built first)]
# A BINARY copied from an earlier build times that build the same way, for a comparison; with
# several BINARYs each setting of a round runs every one in turn (A B, A B, ...), and each
# median is also given as a ratio to the first BINARY's under the same setting and load.
set -euo pipefail
cd "$(dirname "$0")/.."
spec=bench/loaded/plate256.json
if [[ ${1:-} == --spec ]]; then
  [[ $# -ge 2 ]] || { echo "error: --spec needs a file" >&2; exit 2; }
  spec=$2
  shift 2
fi
[[ -f $spec ]] || { echo "error: SPEC '$spec' is not a file" >&2; exit 2; }
rounds=${1:-5}
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "error: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
[[ $# -gt 0 ]] && shift
bins=("$@")
if [[ ${#bins[@]} -eq 0 ]]; then
  ./scripts/build.sh --target lumiflow >/dev/null
  bins=(build/bin/lumiflow)
fi
for bin in "${bins[@]}"; do
  [[ -x $bin ]] || { echo "error: BINARY '$bin' is not an executable file" >&2; exit 2; }
done
echo "spec $spec; binaries: ${bins[*]}"
store=$(mktemp -d)
spinner=
stop_spinner() { [[ -n $spinner ]] && kill -- "-$spinner" 2>/dev/null; spinner=; }
trap 'stop_spinner; rm -rf "$store"' EXIT
last_cpu=$(($(nproc) - 1))

time_case() {  # seconds of one run of binary $1 with --threads $2
  local t0 t1
  t0=$(date +%s.%N)
  "$1" run "$spec" --out "$store" --threads "$2" --force --quiet >/dev/null 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}

measure() {  # $1: label; prints one line per binary and setting
  declare -A times=()
  echo "$1: load average before $(cut -d' ' -f1-3 /proc/loadavg)"
  for ((r = 0; r < rounds; r++)); do
    for t in 1 2 0; do
      for b in "${!bins[@]}"; do times[$b,$t]+="$(time_case "${bins[$b]}" "$t") "; done
    done
  done
  local args=()
  for b in "${!bins[@]}"; do args+=("${bins[$b]}" "${times[$b,1]}" "${times[$b,2]}" "${times[$b,0]}"); done
  /usr/bin/python3 - "$1" "${args[@]}" <<'PY'
import statistics, sys
label, rest = sys.argv[1], sys.argv[2:]
runs = [(rest[k], [list(map(float, s.split())) for s in rest[k + 1:k + 4]]) for k in range(0, len(rest), 4)]
first = [statistics.median(xs) for xs in runs[0][1]]
for b, (binary, settings) in enumerate(runs):
    m1 = statistics.median(settings[0])
    for s, (name, xs) in enumerate(zip(("--threads 1", "--threads 2", "default (0)"), settings)):
        m = statistics.median(xs)
        vs = f"  ratio to {runs[0][0]} {m / first[s]:5.2f}" if len(runs) > 1 and b > 0 else ""
        print(f"{label:<22} {binary:<24} {name:<12} median {m:7.3f} s  min-max {min(xs):.3f}-{max(xs):.3f} s  "
              f"ratio to 1 thread {m / m1:5.2f}{vs}  ({len(xs)} runs)")
PY
  echo "$1: load average after $(cut -d' ' -f1-3 /proc/loadavg)"
}

measure "idle machine"
setsid taskset -c "$last_cpu" bash -c 'while :; do :; done' &
spinner=$!
sleep 1
measure "CPU $last_cpu kept busy"
stop_spinner
