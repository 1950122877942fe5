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

# The baseline matcher's precision/recall over all ordered pairs within each category (thesis
# Table 3.3 layout; README "Benchmark"): the reference row every better matcher must beat.
echo
echo "== baseline precision/recall on the default collection (topomorph evaluate --method baseline)"
"$topomorph" evaluate --method baseline --collection "$build/demo/benchmark"

# All pairs of the default collection into an HDF5 result store (issue 5; README "Result store"):
# the baseline matcher over all 2775 pairs, then GeoTopo over the chairs. Rerunning continues the
# stores (--resume; nothing is recomputed). Under mpirun the same command shards across ranks.
echo
echo "== all-pairs on the default collection (topomorph allpairs --method baseline) into $build/demo/allpairs-baseline"
"$topomorph" allpairs "$build/demo/benchmark" --out "$build/demo/allpairs-baseline" --method baseline --resume
echo
echo "== nearest neighbours (baseline distance) of a few shapes"
"$topomorph" store nearest "$build/demo/allpairs-baseline" chair_000 table_000 bed_000 velocipede_000 airplane_000 -k 3
echo
echo "== GeoTopo all-pairs over the chairs into $build/demo/allpairs-geotopo-chairs"
"$topomorph" allpairs "$build/demo/benchmark/chair" --out "$build/demo/allpairs-geotopo-chairs" --method geotopo --resume
"$topomorph" store nearest "$build/demo/allpairs-geotopo-chairs" chair_000 chair_001 chair_002 -k 3
"$topomorph" store info "$build/demo/allpairs-geotopo-chairs"
