#!/usr/bin/env bash
# Installs every Debian package draftlab needs (idempotent, non-interactive) and configures
# and builds it in build/. Run as root, or as a user with sudo.
#   scripts/setup.sh            install + build
#   scripts/setup.sh --no-install   build only
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libboost-dev libsqlite3-dev sqlite3 libeigen3-dev qt6-base-dev libserialport-dev
  qt6-svg-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  chromium
  libopenmpi-dev openmpi-bin
)

install=1
[ "${1:-}" = "--no-install" ] && install=0

if [ "$install" = 1 ]; then
  missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    sudo=""
    [ "$(id -u)" = 0 ] || sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
fi

jobs=$(nproc)
# The MPI build adds one small library (dist_mpi) and its mpirun test; a plain `draftlab` run is
# still one rank without MPI (docs/reference/mpi.md). DRAFTLAB_CMAKE_ARGS=-DDRAFTLAB_MPI=OFF: none.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DDRAFTLAB_MPI=ON ${DRAFTLAB_CMAKE_ARGS:-}
cmake --build build -j "$jobs"
