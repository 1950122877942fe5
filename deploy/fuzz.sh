#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# deploy/fuzz.sh SECONDS [TARGET...]: builds the libFuzzer targets (tests/fuzz, clang-14 with
# ASan + UBSan, in ${TOPOMORPH_FUZZ_DIR:-build-fuzz}) and runs each for SECONDS seconds, one after
# the other, under `nice`. Seed corpora come from the bad-input fixtures (tests/storage/malformed),
# the shipped samples and, when present, the authors' chair pair; corpora grow in
# build-fuzz/corpus/TARGET. A crash leaves build-fuzz/artifacts/TARGET-crash-* and makes the script
# exit 1 (add it under tests/fuzz/regressions/TARGET/ with the fix; ctest fuzz.replay.TARGET replays that
# folder). Prints each target's executions and new coverage.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:?usage: deploy/fuzz.sh SECONDS [TARGET...]}"
shift
build="${TOPOMORPH_FUZZ_DIR:-$root/build-fuzz}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(topoblender_xml native_graph mesh correspondence_txt labels pair_record task_outcome journal)
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 missing (deploy/install-deps.sh installs clang-14 and libclang-rt-14-dev)" >&2; exit 69; }
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DTOPOMORPH_FUZZ=ON -DTOPOMORPH_BUILD_TESTS=OFF -DTOPOMORPH_BUILD_BENCHMARKS=OFF
fi
nice cmake --build "$build" --target $(printf 'fuzz_%s ' "${targets[@]}") --parallel "${TOPOMORPH_JOBS:-$(nproc)}"

malformed="$root/tests/storage/malformed"
chair="$root/../shared/data/topoblend-CB1_CB2"
seed() {  # seed TARGET: fills build/seeds/TARGET
  local dir="$build/seeds/$1"
  rm -rf "$dir" && mkdir -p "$dir"
  case "$1" in
    topoblender_xml)
      cp "$malformed"/*.xml "$dir"/
      [ -d "$chair" ] && cp "$chair"/Source/*.xml "$dir"/ 2>/dev/null || true ;;
    native_graph) cp "$malformed"/*.json "$root"/deploy/samples/*.json "$dir"/ ;;
    mesh)  # first byte: 0 OBJ, 1 OBJ parts, 2 PLY, 3 OFF
      local i=0
      for f in "$malformed"/meshes/*.obj "$root"/tests/storage/data/*.obj; do
        [ -f "$f" ] || continue
        { printf '\000'; cat "$f"; } >"$dir/obj$i"; { printf '\001'; cat "$f"; } >"$dir/parts$i"; i=$((i + 1))
      done
      printf '\002ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$dir/ply"
      printf '\003OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$dir/off" ;;
    correspondence_txt)
      printf 'Seat Seat\nLeg1 Leg1 Leg2\n' >"$dir/simple.txt"
      [ -f "$chair/correspondence.txt" ] && cp "$chair/correspondence.txt" "$dir/" || true ;;
    labels)
      printf '{"format":"topomorph-labels","version":1,"shape":"s","labels":{"p00":"seat","p01":"leg.front.left","p02":"leg.back","p03":"back"}}' >"$dir/ok.labels" ;;
    journal)
      printf 'commit 1 b000001.bin 256 0123456789abcdef\npublish results.h5 4096 fedcba9876543210\ncommit 2 b0' >"$dir/journal" ;;
    *) printf 'x' >"$dir/empty" ;;
  esac
}

status=0
mkdir -p "$build/artifacts"
for t in "${targets[@]}"; do
  seed "$t"
  mkdir -p "$build/corpus/$t"
  log="$build/fuzz_$t.log"
  echo "== fuzz_$t for $seconds s"
  if nice "$build/tests/fuzz/fuzz_$t" "$build/corpus/$t" "$build/seeds/$t" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" >"$log" 2>&1; then
    :
  else
    status=1
    echo "   FINDING: see $log and $build/artifacts/$t-*"
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|^stat::new_units_added' "$log" | sed 's/^/   /' || true
  grep -E '^#[0-9]+ +DONE' "$log" | tail -1 | sed 's/^/   /' || true
done
exit "$status"
