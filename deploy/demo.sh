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
