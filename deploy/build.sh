#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Configures and builds topomorph (Release, warnings as errors) into ${TOPOMORPH_BUILD_DIR:-build}.
# Shared by test.sh and demo.sh; assumes install-deps.sh has run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TOPOMORPH_BUILD_DIR:-$root/build}"
jobs="${TOPOMORPH_JOBS:-$(nproc)}"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DTOPOMORPH_STRICT=ON "$@"
fi
cmake --build "$build" --parallel "$jobs"
