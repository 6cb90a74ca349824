#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs every shipped experiment at the
# given scale (default quick) into results/, and regenerates report/out/index.html.
# Complete cases are skipped, so a second run with nothing changed takes seconds.
#   scripts/reproduce.sh [quick|full] [extra `lumiflow run` options, e.g. --force]
set -euo pipefail
cd "$(dirname "$0")/.."
scale=${1:-quick}
shift || true
./scripts/build.sh --target lumiflow
build/bin/lumiflow run experiments --scale "$scale" --out results "$@"
/usr/bin/python3 report/make_report.py --results results --out report/out
echo "report: $(pwd)/report/out/index.html"
