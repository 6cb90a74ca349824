#!/usr/bin/env bash
# A/B speed comparison of two revisions: both built side by side, their benchmarks run alternately.
#   scripts/bench-ab.sh [options] REV_A REV_B [FILTER]
#     REV     a commit (HEAD~1, a branch, a hash), or "." for the working tree as it is now
#     FILTER  a Google Benchmark regex over the benchmark names (default: all of them, which takes
#             long); one family, e.g. 'BM_PrimaryRays', 'BM_Frame' or 'Step3D', fits in 10 minutes
#   options:
#     --rounds N    rounds (at least 5, default 7)
#     --min-time S  --benchmark_min_time of each benchmark run (default Google Benchmark's 0.5 s)
#     --gates FILE  gated benchmarks and thresholds (default bench/gates.json)
#     --no-save     do not store the result in bench/history/<machine>/ab/
#   e.g. scripts/bench-ab.sh HEAD~1 HEAD BM_PrimaryRays
#        scripts/bench-ab.sh HEAD . 'BM_Step3D/'        (the uncommitted change against HEAD)
#
# Each revision is exported (git archive; "." copies the working tree's files) into one of two
# build slots, /tmp/lumiflow-ab/slot-{1,2} (LUMIFLOW_AB_DIR moves them), writing only the files
# whose content differs, and built there (Release, only the benchmark programs) in the slot's
# persistent build folder: a rerun builds nothing, and a new revision recompiles only what
# changed since the slot's last one. A slot's first build takes 3 minutes or more on 2 cores;
# where ccache is installed (apt-get install ccache), the second slot's first build reuses the
# first one's objects.
# Then scripts/bench_ab.py runs the rounds: in each, every group of benchmarks (the variants of
# one benchmark that differ only in threads:N) runs once on each side, the groups in random
# order and A, B in random order within a group. It prints per benchmark B/A (geometric mean of
# the per-round ratios) with its 95 % bootstrap interval over the rounds and a verdict (faster,
# slower, no change against the threshold); speed-ups t1/tN, paired within a round, and ratio
# counters (lumiflow_over_embree) compare the same way. The result goes to
# bench/history/<machine>/ab/<A>_<B>.json, which the report's speed page shows.
# Exit status: 1 when a gated metric (bench/gates.json) is slower beyond its threshold, a
# deterministic counter changed or a benchmark failed on B; 2 on errors.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
rounds=7 min_time= gates=bench/gates.json save=1
while (($#)); do
  case $1 in
    --rounds) rounds=${2:?--rounds needs a number}; shift 2 ;;
    --min-time) min_time=${2:?--min-time needs seconds}; shift 2 ;;
    --gates) gates=${2:?--gates needs a file}; shift 2 ;;
    --no-save) save=0; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "error: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
(($# == 2 || $# == 3)) || { usage >&2; exit 2; }
rev_a=$1 rev_b=$2 filter=${3:-.}
[[ $gates == /* ]] || gates=$root/$gates
[[ $rounds =~ ^[0-9]+$ ]] && ((rounds >= 5)) || { echo "error: --rounds must be a number of at least 5" >&2; exit 2; }
ab=${LUMIFLOW_AB_DIR:-/tmp/lumiflow-ab}
mkdir -p "$ab"
exec 8>"$ab/lock"
flock -n 8 || { echo "error: another A/B run holds $ab/lock" >&2; exit 2; }

# resolve REV -> "commit id": the commit, and the id of the slot's content ("worktree" for ".")
resolve() {
  if [[ $1 == . ]]; then
    echo "$(git rev-parse HEAD) worktree"
  else
    local c
    c=$(git rev-parse --verify --quiet "$1^{commit}") || { echo "error: '$1' is not a commit" >&2; return 2; }
    echo "$c $c"
  fi
}
read -r commit_a id_a < <(resolve "$rev_a") || exit 2
read -r commit_b id_b < <(resolve "$rev_b") || exit 2
[[ -n ${commit_a:-} && -n ${commit_b:-} ]] || exit 2
[[ $id_a == "$id_b" && $id_a != worktree ]] && echo "warning: A and B are the same commit (an A/A run: every verdict should be 'no change')" >&2

# pick_slot ID AVOID: the slot that holds ID, else the least recently used one other than AVOID
pick_slot() {
  local s best= oldest=
  for s in 1 2; do
    [[ $s == "$2" ]] && continue
    if [[ -f $ab/slot-$s/id && $(cat "$ab/slot-$s/id") == "$1" ]]; then echo "$s"; return; fi
  done
  for s in 1 2; do
    [[ $s == "$2" ]] && continue
    local t=0
    [[ -f $ab/slot-$s/id ]] && t=$(stat -c %Y "$ab/slot-$s/id")
    if [[ -z $best || $t -lt $oldest ]]; then best=$s oldest=$t; fi
  done
  echo "$best"
}

# build SLOT ID COMMIT: the slot's sources made those of ID, its benchmark programs built
build() {
  local slot=$ab/slot-$1 id=$2 src bld
  src=$slot/src bld=$slot/build
  mkdir -p "$slot"
  rm -f "$slot/id"  # until the build succeeds
  if [[ $id == worktree ]]; then
    /usr/bin/python3 scripts/bench_ab.py sync "$src" --worktree
  else
    /usr/bin/python3 scripts/bench_ab.py sync "$src" --rev "$id"
  fi
  (
    exec 9>/tmp/lumiflow-build.lock  # the lock of scripts/build.sh: one build at a time
    flock -n 9 || { echo "   waiting for the build lock (another build runs)" >&2; flock 9; }
    if [[ ! -f $bld/build.ninja ]]; then
      local launcher=()
      command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
      cmake -S "$src" -B "$bld" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLUMIFLOW_BUILD_TESTS=OFF -DLUMIFLOW_BUILD_BENCH=ON \
        "${launcher[@]}" >"$slot/build.log" 2>&1
    fi
    local targets
    if grep -q 'lumiflow-benchmarks' "$src/bench/CMakeLists.txt"; then
      targets=(lumiflow-benchmarks)
    else  # older revisions: the programs one by one
      mapfile -t targets < <(ninja -C "$bld" -t targets all | sed -n 's/^\(lumiflow-bench-[a-z0-9]*\): .*/\1/p' | sort -u)
    fi
    rm -f "$bld"/bin/lumiflow-bench-*  # no stale program of another revision
    cmake --build "$bld" --target "${targets[@]}" >>"$slot/build.log" 2>&1
  ) || { echo "error: the build of $id in $slot failed; the end of $slot/build.log:" >&2; tail -20 "$slot/build.log" >&2; return 2; }
  echo "$id" > "$slot/id"
}

export CCACHE_BASEDIR=$ab  # where ccache is installed, the two slots share its compiled objects
start=$SECONDS
slot_a=$(pick_slot "$id_a" "")
slot_b=$(pick_slot "$id_b" "$slot_a")
for side in a b; do
  slot_var=slot_$side id_var=id_$side rev_var=rev_$side
  echo "== building $side = ${!rev_var} in $ab/slot-${!slot_var}" >&2
  t0=$SECONDS
  build "${!slot_var}" "${!id_var}" || exit 2
  echo "   built in $((SECONDS - t0)) s" >&2
done

dirty_a=() dirty_b=()
[[ $id_a == worktree && -n $(git status --porcelain --untracked-files=no) ]] && dirty_a=(--a-dirty)
[[ $id_b == worktree && -n $(git status --porcelain --untracked-files=no) ]] && dirty_b=(--b-dirty)
name() { if [[ $2 == worktree ]]; then echo "${1:0:12}+worktree"; else echo "${1:0:12}"; fi; }
label="$(name "$commit_a" "$id_a")_$(name "$commit_b" "$id_b")"
work=$ab/runs/$label-$(date -u +%Y%m%dT%H%M%SZ)
save_args=()
((save)) && save_args=(--save "bench/history/$(scripts/machine-id.sh)/ab/$label.json")
status=0
/usr/bin/python3 scripts/bench_ab.py run "$work" \
  --a-bin "$ab/slot-$slot_a/build/bin" --a-rev "$rev_a" --a-commit "$commit_a" "${dirty_a[@]}" \
  --b-bin "$ab/slot-$slot_b/build/bin" --b-rev "$rev_b" --b-commit "$commit_b" "${dirty_b[@]}" \
  --filter "$filter" --rounds "$rounds" ${min_time:+--min-time "$min_time"} --gates "$gates" \
  "${save_args[@]}" || status=$?
echo "A/B took $(((SECONDS - start) / 60)) min $(((SECONDS - start) % 60)) s (builds included); rounds in $work" >&2
exit $status
