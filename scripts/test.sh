#!/usr/bin/env bash
# The test command: installs what is missing, builds everything (Release), and runs the
# whole ctest suite (labels unit, physics, golden, slow). Extra arguments go to ctest,
# e.g. `scripts/test.sh -L physics` or `scripts/test.sh -LE slow`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
ctest --preset release "$@"
