#!/usr/bin/env bash
# Regenerates docs/parameters.md from the documentation tables in the code (see
# solvers/core/param_docs.h). Fails, leaving the file as it was, when a solver reads a key
# its table does not document or documents a key it never reads.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh --target lumiflow >/dev/null
tmp=$(mktemp docs/parameters.md.XXXXXX)
trap 'rm -f "$tmp"' EXIT
build/bin/lumiflow list --solvers --params --markdown >"$tmp"
mv "$tmp" docs/parameters.md
trap - EXIT
echo "docs/parameters.md: $(grep -c '^| `' docs/parameters.md) parameters of $(grep -c '^## ' docs/parameters.md) solvers"
