// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the pictures `render` and `report` draw from stored runs — a blend run's strips, a
// store's heatmap and its exploration map — read through the storage readers and laid out by
// core/render. Shared by engine/cli/render_command.cpp and engine/cli/report_command.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/render/blend_strip.h"
#include "core/render/draw_list.h"
#include "storage/allpairs_manifest.h"
#include "storage/analysis_store.h"
#include "storage/blend_reader.h"
#include "storage/store_reader.h"

namespace topomorph::engine {

/// The blend run folders DIR names: DIR itself when it holds a blend run (blends.h5 or a journal
/// of one; `topomorph blend --out`), else the run folders of a store, DIR/blends/<RUN>/ (`topomorph
/// blends`), sorted by name; with `run` given only DIR/blends/<run>. Empty when DIR is a store
/// without blend runs. \throw MissingInput when DIR does not exist, or `run` is given and absent
[[nodiscard]] std::vector<std::filesystem::path> blend_run_folders(const std::filesystem::path& dir, const std::string& run = {});

/// The one place a blend run is opened for a pair (the multi-pair BlendReader::open(dir, source,
/// target) replaces its body). \throw MissingInput / StoreError from BlendReader::open; NotFound
/// when the run does not hold the blend source → target
[[nodiscard]] storage::BlendReader open_blend_run(const std::filesystem::path& run, const std::string& source,
                                                  const std::string& target);

/// The run among `runs` that holds the blend source → target, opened.
/// \throw NotFound naming DIR, the pair and the pairs that are there
[[nodiscard]] storage::BlendReader find_blend_run(const std::vector<std::filesystem::path>& runs,
                                                  const std::filesystem::path& dir, const std::string& source,
                                                  const std::string& target);

/// The pairs the runs hold (for listings and messages): with open_blend_run the only places a run
/// is opened, so the multi-pair reader changes these two. A run that does not open is listed with
/// the reason in `error` and empty names.
struct BlendRunPair {
  std::filesystem::path run{};
  std::string source{};
  std::string target{};
  std::string error{};
};
[[nodiscard]] std::vector<BlendRunPair> blend_run_pairs(const std::vector<std::filesystem::path>& runs);

/// The frames of path `path`: the source, every sample index 0 .. sampled − 1 (kept ones with their
/// graph and deviations, the others as rejected cells), the target.
/// \throw NotFound when the path does not exist; InvalidInput when it failed (naming its error)
[[nodiscard]] std::vector<BlendStripFrame> path_frames(const storage::BlendReader& reader, std::uint32_t path);
/// The frames of the pair's k distinct in-betweens (ascending t), between source and target.
/// \throw NotFound when the run marked none
[[nodiscard]] std::vector<BlendStripFrame> distinct_frames(const storage::BlendReader& reader);
/// Path `path`'s line of facts: "path 3: rank 0, score 0.91, kept 12 of 20 (rejected: global 2,
/// group 5, contact 1)".
[[nodiscard]] std::string path_summary(const storage::BlendReader& reader, std::uint32_t path);

/// The shapes' categories when the store knows them: the folder each shape was read from
/// (DIR/<category>/<name>.xml, a labelled collection) or, failing that, a generated collection's
/// name prefix ("chair_003"). Empty when neither names a category for every shape, or when every
/// shape would be its own group (or all one).
[[nodiscard]] std::vector<std::string> known_categories(const storage::AllPairsManifest& m);

/// The store's distance matrix as a heatmap ordered by category (known_categories) or cluster.
/// `ordering` is set to "category" or "cluster". \throw NotFound when no pair is computed yet
[[nodiscard]] DrawList store_heatmap(const storage::StoreReader& reader, int width, int height, std::string& ordering);

/// The stored exploration map with a thumbnail of every shape (its graph from the store's
/// manifest), medoids (k-medoids) framed and named, frames coloured by shape cluster (or category).
/// \throw MissingInput naming `topomorph analyze --embedding` when the analysis holds no map
[[nodiscard]] DrawList store_map(const storage::AnalysisReader& analysis, const storage::AllPairsManifest& manifest, int width,
                                 int height);

}  // namespace topomorph::engine
