#!/usr/bin/env bash
# Installs every Debian package MitralSPH needs to build, test and run.
# Idempotent: apt-get install -y on packages already present does nothing.
# Works on a bare Debian 12 as root (or via sudo when run as another user).
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

packages=(
  build-essential cmake pkg-config git ca-certificates
  libeigen3-dev nlohmann-json3-dev
  libhdf5-dev hdf5-tools
  libsqlite3-dev sqlite3
  libboost1.81-dev
  libssl-dev openssl
  clang libclang-rt-14-dev libomp-14-dev
  libgtest-dev libgmock-dev googletest
  python3 python3-numpy python3-h5py python3-matplotlib python3-pytest
  python3-venv python3-setuptools python3-wheel python3-jsonschema python3-yaml
  curl
  slurm-wlm munge
  chromium chromium-driver
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
