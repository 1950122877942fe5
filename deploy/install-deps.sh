#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs every Debian 12 package that topomorph's build, tests, demo and tools need.
# Idempotent: packages already present are not reinstalled and apt is not even consulted.
# Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libtbb-dev libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libhdf5-dev hdf5-tools
  openmpi-bin libopenmpi-dev
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc protobuf-compiler libprotobuf-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libpugixml-dev libxxhash-dev
  libcairo2-dev
  python3 procps
  python3-grpcio openssl
  clang-format clang-tidy
  clang-14 libclang-rt-14-dev
  chromium
)

# Packages wanted only for a command they provide: a machine whose Node.js comes from another
# repository (NodeSource's nodejs bundles npm) already has the command, and Debian's npm package
# cannot be installed beside that nodejs ("held broken packages"), so the command decides.
command_packages=(node:nodejs npm:npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
for entry in "${command_packages[@]}"; do
  command -v "${entry%%:*}" >/dev/null 2>&1 || missing+=("${entry#*:}")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all $((${#packages[@]} + ${#command_packages[@]})) packages present" >&2
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 77; }
  as_root=(sudo)
fi

echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
