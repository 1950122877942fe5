#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# One command: install what is missing, build, and run the whole test suite. Non-zero on any
# failure. Extra arguments go to ctest (e.g. `deploy/test.sh -L fast`). After the suite it runs the
# sanitizer stage, deploy/sanitize.sh (ASan + UBSan build in build-sanitize and its fast tests;
# README "Sanitizers and fuzzing" gives its CI time; it prints its own wall and CPU seconds). It
# reuses this build's CGAL objects through ccache, so it runs after it. TOPOMORPH_SANITIZE_TESTS=0
# skips it for local iteration.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build="${TOPOMORPH_BUILD_DIR:-$root/build}"
jobs="${TOPOMORPH_JOBS:-$(nproc)}"
# MPI tests run as root in CI containers and oversubscribe the two cores (ECOSYSTEM-NOTES 6).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
(cd "$build" && ctest --output-on-failure --timeout 900 -j "$jobs" "$@")

if [ "${TOPOMORPH_SANITIZE_TESTS:-1}" != 0 ]; then
  "$root/deploy/sanitize.sh"
fi
