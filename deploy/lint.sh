#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The static checks CI runs (ctest label `lint`, so deploy/test.sh runs them):
#   deploy/lint.sh format   [BUILD]   every source formatted by .clang-format (clang-format 14)
#   deploy/lint.sh layering [BUILD]   includes point one way (deploy/check_layering.py)
#   deploy/lint.sh tidy     [BUILD [DIR...]]
#                                     the .clang-tidy profile over the storage, workers, scheduler
#                                     and engine translation units (they include every core header;
#                                     core's own .cpp files, Eigen- and CGAL-heavy, take too long
#                                     for CI: `deploy/lint.sh tidy-all` checks them too); DIR...
#                                     (folders or files) limits it to those (ctest runs one test per share)
#   deploy/lint.sh all      [BUILD]
# BUILD (default build/) must hold compile_commands.json for tidy. Non-zero on any finding.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
what="${1:-all}"
build="${2:-${TOPOMORPH_BUILD_DIR:-$root/build}}"
cd "$root"

sources() { find core storage workers scheduler engine proto tests -name '*.h' -o -name '*.cpp' | sort; }

run_format() {
  local bad
  bad=$(sources | xargs clang-format --dry-run --Werror 2>&1 | grep -E '^[^ ].*: error:' | cut -d: -f1 | sort -u || true)
  if [ -n "$bad" ]; then
    echo "lint format: not formatted (run clang-format -i on them):"
    echo "$bad"
    return 1
  fi
  echo "lint format: every source formatted"
}

# run_tidy DIR...: the profile over every .cpp below those folders; the log is named after them so
# that ctest's shares can run side by side.
run_tidy() {
  local files log
  files=$(find "$@" -name '*.cpp' | sort)
  [ -n "$files" ] || { echo "lint tidy: no translation units under $*"; return 1; }
  log="$build/clang-tidy$(printf -- '-%s' "$@" | tr '/.' '__').log"
  [ -f "$build/compile_commands.json" ] || { echo "lint tidy: $build/compile_commands.json missing (configure first)"; return 1; }
  # -Wno-unknown-warning-option: the build's GCC-only warning flags mean nothing to clang.
  if ! echo "$files" | xargs -P "$(nproc)" -n 4 clang-tidy-14 -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option \
      >"$log" 2>&1; then
    grep -E '^/.*(warning|error):' "$log" | sort -u
    echo "lint tidy: findings above (full log: $log)"
    return 1
  fi
  echo "lint tidy: $(echo "$files" | wc -l) translation units under $* clean"
}

tidy_dirs=(storage workers scheduler engine)

case "$what" in
  format) run_format ;;
  layering) python3 deploy/check_layering.py ;;
  tidy)
    shift $(($# < 2 ? $# : 2))
    if [ $# -gt 0 ]; then run_tidy "$@"; else run_tidy "${tidy_dirs[@]}"; fi ;;
  tidy-all) run_tidy core "${tidy_dirs[@]}" ;;
  all) run_format && python3 deploy/check_layering.py && run_tidy "${tidy_dirs[@]}" ;;
  *) echo "usage: deploy/lint.sh format|layering|tidy|tidy-all|all [BUILD] (tidy: [BUILD [DIR...]])" >&2; exit 64 ;;
esac
