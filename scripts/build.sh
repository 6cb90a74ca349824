#!/usr/bin/env bash
# Configures (once) and builds the Release tree in build/. Extra arguments go to
# `cmake --build` (e.g. `--target lumiflow`). Builds are serialised with a lock so that
# two builds never compete for the machine's cores.
set -euo pipefail
cd "$(dirname "$0")/.."
"$(dirname "$0")/install-deps.sh"
preset=${LUMIFLOW_PRESET:-release}
dir=build
[[ $preset == debug ]] && dir=build-debug
exec 9>/tmp/lumiflow-build.lock
flock 9
if [[ ! -f $dir/build.ninja ]]; then
  cmake --preset "$preset" >/dev/null
fi
cmake --build --preset "$preset" "$@"
