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

# Mesh ingestion (issue 16; README "Mesh ingestion"): one shape rebuilt from its part meshes alone
# (curves / sheets, contacts and symmetry groups found from the meshes); it prints its summary.
echo
echo "== a structure graph from part meshes alone (topomorph ingest chair_000's meshes)"
"$topomorph" ingest "$build/demo/benchmark/chair/meshes/chair_000" --out "$build/demo/ingested/chair_000.xml"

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

# The collection analyses (issue 12; README "Collection analyses"): the ranking of every collection
# distance, the medoid of each category, k-medoids, shape clusters, co-analysis part classes, the
# exploration map and transitive correspondences, written into $store/analysis/ (rerun: replaced).
echo
echo "== collection analyses of the store (topomorph analyze): medoids per category and the other figures"
"$topomorph" analyze "$store"

# Blends at scale (issue 11; README "Blends at scale"): every shape with its nearest one in the store,
# 4 paths x 6 in-betweens per pair with the stored correspondences, into $store/blends/demo (rerun:
# made afresh); then the distinct in-betweens on the best path of the first pair, meshed from the
# store (topomorph mesh RESULTS --pair A B --path P --index I).
echo
echo "== blends over the store's nearest pairs (topomorph blends --pairs nearest:1) into $store/blends/demo"
rm -rf "$store/blends/demo"
blends_status=0
blends_out=$("$topomorph" blends "$store" --pairs nearest:1 --paths 4 --inbetweens 6 -k 2 --seed 2026 --run demo) ||
  blends_status=$?
printf '%s\n' "$blends_out" | sed -n 1,8p
# Exit 2: some pair could not be blended (each named above); the others are in the run.
[ "$blends_status" -eq 0 ] || [ "$blends_status" -eq 2 ] || exit "$blends_status"
first_pair=$(echo "$blends_out" | awk '/ -> .* kept, best path/ {sub(":", "", $3); print $1, $3; exit}')
if [ -n "$first_pair" ]; then
  set -- $first_pair
  best=$("$topomorph" blend-show "$store/blends/demo" --pair "$1" "$2" | awk '$1 == "rank" && $2 == 0 {print $4; exit}')
  indices=$("$topomorph" blend-show "$store/blends/demo" --pair "$1" "$2" --path "$best" | awk '$1 == "index" && $NF == "distinct" {print $2}')
  # No distinct one on the best path: its first kept in-between.
  [ -n "$indices" ] ||
    indices=$("$topomorph" blend-show "$store/blends/demo" --pair "$1" "$2" --path "$best" | awk '$1 == "index" {print $2; exit}')
  for index in $indices; do
    "$topomorph" mesh "$store" --run demo --pair "$1" "$2" --path "$best" --index "$index" \
      --out "$build/demo/blends_${1}_${2}_path${best}_$index.obj"
  done
  set --
fi

# Blending (issue 10; README "Blending"): chair_000 and its nearest shape in the store, 8 stochastic
# paths x 8 in-betweens, filtered, ranked, the 3 distinct ones marked; then the default schedule at
# t = 0.5 (blend-at), meshed on demand from its graph file.
nearest=$("$topomorph" store nearest "$store" chair_000 -k 1 | awk '{print $2}')
blend_dir="$build/demo/blend"
source_shape="$build/demo/benchmark/chair/chair_000.xml"
target_shape="$build/demo/benchmark/${nearest%%_*}/$nearest.xml"
echo
echo "== blending chair_000 with its nearest shape $nearest (topomorph blend, blend-at, mesh) into $blend_dir"
rm -rf "$blend_dir"
"$topomorph" blend "$source_shape" "$target_shape" --paths 8 --inbetweens 8 --seed 2026 -k 3 --out "$blend_dir/run"
"$topomorph" blend-at "$source_shape" "$target_shape" --t 0.5 --out "$blend_dir/inbetween_0.5.json"
"$topomorph" mesh "$blend_dir/inbetween_0.5.json" --out "$blend_dir/inbetween_0.5.obj"

# The query service (issue 13; README "Query service"): serve the store on loopback, ask it the
# nearest neighbours of one shape, one correspondence and one live in-between with `topomorph query`,
# then stop it.
echo
echo "== the query service: topomorph serve on loopback, asked with topomorph query"
serve_out="$build/demo/serve.out"
"$topomorph" serve "$store" --listen 127.0.0.1:0 >"$serve_out" &
serve_pid=$!
trap 'kill -TERM "$serve_pid" 2>/dev/null || true' EXIT
port=
for _ in $(seq 1 500); do
  port=$(sed -n 's/^listening 127\.0\.0\.1:0 port \([0-9]*\).*/\1/p' "$serve_out")
  [ -n "$port" ] && break
  sleep 0.02
done
[ -n "$port" ] || { echo "the server did not start" >&2; exit 70; }
"$topomorph" query "127.0.0.1:$port" status
"$topomorph" query "127.0.0.1:$port" nearest chair_000 -k 3
"$topomorph" query "127.0.0.1:$port" correspondence chair_000 chair_001
"$topomorph" query "127.0.0.1:$port" inbetween chair_000 chair_001 --t 0.5 --out "$build/demo/live-inbetween.json"
kill -TERM "$serve_pid"
wait "$serve_pid"
trap - EXIT

# Pictures and the offline report (issue 17; README "Pictures and the report"): the best blend path
# above as a strip, then a static HTML report of the store (summary, P/R tables, heatmap, nearest
# neighbours, correspondences, the blend run, the exploration map), every file inside one folder.
echo
echo "== pictures: the best blend path (topomorph render blend) and the store's report (topomorph report)"
"$topomorph" render blend "$blend_dir/run" --pair chair_000 "$nearest" --out "$build/demo/blend-strip.png"
"$topomorph" report "$store" --blend-run "$blend_dir/run" --out "$build/demo/report"
echo "open the report in a browser: file://$build/demo/report/index.html"
