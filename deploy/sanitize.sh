#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The sanitizer stage of CI: builds topomorph with AddressSanitizer + UndefinedBehaviorSanitizer
# (CMake option TOPOMORPH_SANITIZE) in ${TOPOMORPH_SANITIZE_DIR:-build-sanitize} and runs fast
# tests there. Any sanitizer report aborts its test (-fno-sanitize-recover, halt_on_error), so the
# stage fails. Benchmarks are not built in this configuration.
#
# By default it builds the test binaries CI can afford (README "Sanitizers and fuzzing" gives the
# measured cost): core (geometry, graph, common), blend (in-betweens, where a use-after-free once
# hid), storage (the readers of untrusted bytes and the store) and the fuzz-regression replays.
# TOPOMORPH_SANITIZE_ALL=1 builds and runs every fast test instead (geotopo, collection,
# reconstruction, workers, scheduler and the tests that spawn the `topomorph` executable too).
# Extra arguments go to ctest.
#
# Cost (README "Sanitizers and fuzzing" gives the measured time): the CGAL firewall translation
# units (core/geometry/cgal/*.cpp, ~40 s and 1.6 GB each) are NOT instrumented here — CMake's
# TOPOMORPH_SANITIZE leaves the topomorph_core_cgal object library with exactly the main build's
# command line, so after deploy/build.sh ccache serves them (their compile command holds no path of
# the build folder, so this needs no ccache base_dir). Everything that calls them is instrumented,
# at -O1. Run after deploy/build.sh with the same ccache, the stage compiles only instrumented code.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TOPOMORPH_SANITIZE_DIR:-$root/build-sanitize}"
jobs="${TOPOMORPH_JOBS:-$(nproc)}"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DTOPOMORPH_STRICT=ON \
    -DTOPOMORPH_SANITIZE=ON -DTOPOMORPH_BUILD_BENCHMARKS=OFF
fi
# The stage's cost, for CI's log (README "Sanitizers and fuzzing"): wall seconds of each phase and
# the CPU seconds of everything it ran (bash's `times`: children's user and system time).
phase="build"
started=$SECONDS
report_cost() {
  local record cpu
  record="$(mktemp)"
  times >"$record"  # in this shell: in a pipe or $( ) the builtin would report a fresh subshell's zeros
  cpu="$(tail -1 "$record")"
  rm -f "$record"
  echo "sanitize: $phase phase: $((SECONDS - started)) s wall; CPU of the stage so far (user, system): $cpu" >&2
}
trap report_cost EXIT
if [ "${TOPOMORPH_SANITIZE_ALL:-0}" != 0 ]; then
  cmake --build "$build" --parallel "$jobs"
else
  targets=(topomorph_core_tests topomorph_blend_tests topomorph_storage_tests
           fuzz_replay_labels fuzz_replay_topoblender_xml fuzz_replay_native_graph fuzz_replay_correspondence_txt)
  cmake --build "$build" --parallel "$jobs" --target "${targets[@]}"
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# Leaks inside Open MPI's and HDF5's process-lifetime caches are theirs (deploy/lsan.supp).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$root/deploy/lsan.supp:${LSAN_OPTIONS:-}"
report_cost
phase="test"
started=$SECONDS
cd "$build"
# Binaries not built in this configuration appear to ctest as NAME_NOT_BUILT: leave them out.
ctest --output-on-failure --timeout 1800 -j "$jobs" -L fast -E '_NOT_BUILT$' "$@"
