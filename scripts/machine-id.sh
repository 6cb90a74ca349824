#!/usr/bin/env bash
# This machine's key in bench/history/: CPU model, core count, memory (GiB, rounded) and a
# short hash of the CPU's feature flags, so that two (virtual) machines that share a CPU name
# but differ in cores, memory or instruction set keep apart histories.
#   scripts/machine-id.sh      e.g. AMD-EPYC-2cores-24GiB-3f9a1c
# LUMIFLOW_MACHINE_KEY, when set, is printed instead (tests, or to merge two keys by hand).
set -euo pipefail
if [[ -n ${LUMIFLOW_MACHINE_KEY:-} ]]; then echo "$LUMIFLOW_MACHINE_KEY"; exit 0; fi
model=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | tr -cs 'A-Za-z0-9' '-' | sed 's/^-//; s/-$//')
cores=$(getconf _NPROCESSORS_ONLN)
mem=$(awk '/^MemTotal:/ { printf "%d", $2 / 1048576 + 0.5 }' /proc/meminfo)
flags=$(grep -m1 -E '^(flags|Features)' /proc/cpuinfo | cut -d: -f2 | tr ' ' '\n' | sed '/^$/d' | sort | sha256sum | cut -c1-6)
echo "${model:-unknown}-${cores}cores-${mem}GiB-${flags}"
