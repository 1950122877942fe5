#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# One command: install what is missing, build, and run the main job on the bundled sample data.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh" >&2
build="${TOPOMORPH_BUILD_DIR:-$root/build}"
topomorph="$build/engine/topomorph"

echo "== the shipped sample shape (deploy/samples/bar_stool.json)"
"$topomorph" info "$root/deploy/samples/bar_stool.json"

# The default benchmark collection (issue 3): 5 categories x 15 shapes, fixed seed, written as
# TopoBlender XML + OBJ meshes + ground-truth labels. Rerunning rewrites the same files.
echo
echo "== the default benchmark collection (topomorph generate, seed 2026) in $build/demo/benchmark"
"$topomorph" generate --category all --count 15 --seed 2026 --out "$build/demo/benchmark"

# Precision/recall of the baseline and of GeoTopo over all ordered pairs within each category
# (thesis Table 3.3 layout; README "Benchmark"): the baseline is the row GeoTopo must beat.
echo
echo "== precision/recall on the default collection: baseline, GeoTopo without symmetry groups (the ablation), GeoTopo"
"$topomorph" evaluate --method baseline --method geotopo-nosym --method geotopo --collection "$build/demo/benchmark"

# The main job (issue 5; README "Result store"): GeoTopo correspondence of all 2775 pairs of the
# default collection into an HDF5 result store, on every local core. Rerunning continues the store
# (--resume: nothing committed is recomputed). Under mpirun the same command shards across ranks.
store="$build/demo/allpairs-geotopo"
echo
echo "== all-pairs GeoTopo on the default collection (topomorph allpairs) into $store"
status=0
"$topomorph" allpairs --collection "$build/demo/benchmark" --out "$store" --method geotopo --resume || status=$?
if [ "$status" -eq 74 ] && [ -f "$store/manifest.json" ]; then
  # The store was made by another topomorph or with other matcher parameters (the refusal above
  # names the difference): keep it beside, and start this run's store afresh.
  rm -rf "$store.previous"
  mv "$store" "$store.previous"
  echo "(kept the earlier store as $store.previous)"
  status=0
  "$topomorph" allpairs --collection "$build/demo/benchmark" --out "$store" --method geotopo || status=$?
fi
[ "$status" -eq 0 ] || exit "$status"
echo
echo "== nearest neighbours by GeoTopo distance"
"$topomorph" store nearest "$store" chair_000 table_000 bed_000 velocipede_000 airplane_000 -k 3
echo
"$topomorph" store info "$store"
