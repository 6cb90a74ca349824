#!/usr/bin/env bash
# A short name for this machine's CPU and core count: baselines are per machine.
model=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | tr -cs 'A-Za-z0-9' '-' | sed 's/^-//; s/-$//')
echo "${model:-unknown}-$(nproc)cores"
