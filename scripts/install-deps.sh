#!/usr/bin/env bash
# Installs the Debian packages lumiflow needs, if any is missing (quiet when all are there).
#   scripts/install-deps.sh            the build's packages, the field outputs' libraries and their
#                                      readers, the report's browser check (chromium, CJK fonts) and
#                                      the animations' encoder (ffmpeg, with ffprobe)
#   scripts/install-deps.sh --anchors  ... and the optional speed anchors: Embree 3
#                                      (libembree-dev), which bench/render times against
#   scripts/install-deps.sh --workflows  ... and the workflow engines the cluster tests run:
#                                      Snakemake, and a Slurm controller, node daemon and
#                                      client with MUNGE (started only by tests/scripts/slurm_test.sh)
# The options combine.
set -euo pipefail
anchors=0
workflows=0
while (($# > 0)); do
  case $1 in
    --anchors) anchors=1 ;;
    --workflows) workflows=1 ;;
    *) echo "usage: scripts/install-deps.sh [--anchors] [--workflows]" >&2; exit 2 ;;
  esac
  shift
done
packages=(
  cmake ninja-build g++ git
  googletest libgtest-dev libbenchmark-dev libbenchmark-tools
  nlohmann-json3-dev libvalijson-dev libeigen3-dev libstb-dev libcli11-dev libfmt-dev
  python3 python3-pandas python3-matplotlib python3-scipy
  libopenexr-dev libopenvdb-dev python3-openvdb python3-meshio
  chromium fonts-noto-cjk
  ffmpeg
)
((anchors)) && packages+=(libembree-dev)
((workflows)) && packages+=(snakemake slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0
echo "Installing missing Debian packages: ${missing[*]}" >&2
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "error: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
