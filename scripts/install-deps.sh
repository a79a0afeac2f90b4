#!/usr/bin/env bash
# Installs the Debian 12 packages dlap needs, only those missing. Idempotent; run as root
# (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libcgal-dev libeigen3-dev libboost-dev libtbb-dev libgmp-dev libmpfr-dev zlib1g-dev
  libmuparser-dev libcli11-dev nlohmann-json3-dev
  libspectra-dev
  libnifti2-dev libtiff-dev libhdf5-dev libteem-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib
  python3-dev pybind11-dev python3-numpy python3-scipy python3-pytest python3-meshio
  doxygen povray
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "dlap: all build dependencies are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "dlap: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
