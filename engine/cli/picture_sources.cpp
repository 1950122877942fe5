// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: pictures drawn from stored runs.
#include "engine/cli/picture_sources.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/collection/distance_matrix.h"
#include "core/common/errors.h"
#include "core/render/exploration_map.h"
#include "core/render/pictures.h"
#include "core/synthetic/collection.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"

namespace topomorph::engine {
namespace fs = std::filesystem;
namespace {

/// A blend run folder: its consolidated file, or a manifest of run kind "blend" (a run that has
/// not published blends.h5 yet: opening it then says so).
bool is_blend_run(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / storage::schema::kBlendsFile, ec)) return true;
  std::ifstream in(dir / storage::schema::kManifestFile);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  const auto j = nlohmann::json::parse(text.str(), nullptr, false);
  return j.is_object() && j.value("run_kind", "") == storage::schema::kRunBlend;
}

}  // namespace

std::vector<fs::path> blend_run_folders(const fs::path& dir, const std::string& run) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw MissingInput(dir.string() + ": no such folder (expected a blend run or a result store)");
  const fs::path runs_dir = dir / "blends";
  if (!run.empty()) {
    const fs::path one = runs_dir / run;
    if (!is_blend_run(one))
      throw MissingInput(fmt::format("{}: no blend run named '{}' (looked in {})", dir.string(), run, runs_dir.string()));
    return {one};
  }
  if (is_blend_run(dir)) return {dir};
  std::vector<fs::path> out;
  if (fs::is_directory(runs_dir, ec))
    for (const auto& entry : fs::directory_iterator(runs_dir, ec))
      if (entry.is_directory() && is_blend_run(entry.path())) out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

storage::BlendReader open_blend_run(const fs::path& run, const std::string& source, const std::string& target) {
  return storage::BlendReader::open(run, source, target);
}

std::vector<BlendRunPair> blend_run_pairs(const std::vector<fs::path>& runs) {
  std::vector<BlendRunPair> out;
  for (const auto& run : runs) {
    try {
      for (const storage::BlendPairSummary& pair : storage::list_blend_pairs(run)) out.push_back({run, pair.source, pair.target});
    } catch (const Error& e) {
      out.push_back({.run = run, .error = e.what()});
    }
  }
  return out;
}

storage::BlendReader find_blend_run(const std::vector<fs::path>& runs, const fs::path& dir, const std::string& source,
                                    const std::string& target) {
  if (runs.empty())
    throw MissingInput(dir.string() + ": no blend runs (run `topomorph blend SRC TGT --out DIR` or `topomorph blends RESULTS`)");
  if (runs.size() == 1) return open_blend_run(runs.front(), source, target);
  std::vector<std::string> there;
  for (const auto& p : blend_run_pairs(runs)) {
    if (!p.error.empty()) continue;
    if (p.source == source && p.target == target) return open_blend_run(p.run, source, target);
    there.push_back(fmt::format("{} -> {} ({})", p.source, p.target, p.run.filename().string()));
  }
  throw NotFound(fmt::format("{}: no blend run of {} -> {}; the runs hold: {}", dir.string(), source, target,
                             there.empty() ? std::string("none readable") : fmt::format("{}", fmt::join(there, ", "))));
}

std::vector<BlendStripFrame> path_frames(const storage::BlendReader& reader, std::uint32_t path) {
  const std::vector<storage::BlendInBetweenInfo> kept = reader.inbetweens(path);
  const storage::BlendPathInfo& info = reader.paths().at(path);
  if (!info.ok)
    throw InvalidInput(fmt::format("blend {} -> {}: path {} failed{}", reader.source_name(), reader.target_name(), path,
                                   info.error.empty() ? std::string() : ": " + info.error));
  std::vector<BlendStripFrame> frames;
  frames.push_back({.kind = StripFrameKind::Source, .graph = reader.read_source(), .path = path, .t = 0.0});
  const std::uint32_t sampled = std::max(info.sampled, kept.empty() ? 0U : kept.back().index + 1);
  std::size_t next = 0;
  for (std::uint32_t index = 0; index < sampled; ++index) {
    if (next < kept.size() && kept[next].index == index) {
      const storage::BlendInBetweenInfo& b = kept[next++];
      frames.push_back({.kind = StripFrameKind::Kept,
                        .graph = reader.read_inbetween(path, index),
                        .path = path,
                        .index = index,
                        .t = b.t,
                        .scores = b.scores,
                        .is_distinct = b.distinct});
    } else {
      frames.push_back({.kind = StripFrameKind::Rejected, .path = path, .index = index});
    }
  }
  frames.push_back({.kind = StripFrameKind::Target, .graph = reader.read_target(), .path = path, .t = 1.0});
  return frames;
}

std::vector<BlendStripFrame> distinct_frames(const storage::BlendReader& reader) {
  std::vector<storage::BlendInBetweenInfo> chosen = reader.distinct();
  if (chosen.empty())
    throw NotFound(fmt::format("blend {} -> {}: the run marked no distinct in-betweens (no path kept any)", reader.source_name(),
                               reader.target_name()));
  std::stable_sort(chosen.begin(), chosen.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  std::vector<BlendStripFrame> frames;
  frames.push_back({.kind = StripFrameKind::Source, .graph = reader.read_source(), .t = 0.0});
  for (const auto& b : chosen)
    frames.push_back({.kind = StripFrameKind::Kept,
                      .graph = reader.read_inbetween(b.path, b.index),
                      .path = b.path,
                      .index = b.index,
                      .t = b.t,
                      .scores = b.scores,
                      .is_distinct = true,
                      .shows_path = true});
  frames.push_back({.kind = StripFrameKind::Target, .graph = reader.read_target(), .t = 1.0});
  return frames;
}

std::string path_summary(const storage::BlendReader& reader, std::uint32_t path) {
  const storage::BlendPathInfo& p = reader.paths().at(path);
  if (!p.ok) return fmt::format("path {}: failed: {}", path, p.error);
  return fmt::format(
      "path {}: rank {}, score {:.4f}, kept {} of {} (rejected: global symmetry {}, group symmetry {}, contact {})", path, p.rank,
      p.score, p.kept, p.sampled, p.rejected_global, p.rejected_group, p.rejected_contact);
}

std::vector<std::string> known_categories(const storage::AllPairsManifest& m) {
  const auto usable = [&](const std::vector<std::string>& groups) {
    if (groups.size() != m.shapes.size()) return false;
    const std::set<std::string> distinct(groups.begin(), groups.end());
    return distinct.size() >= 2 && distinct.size() < groups.size() && !distinct.contains("");
  };
  std::vector<std::string> folders;
  std::vector<std::string> prefixes;
  for (const auto& s : m.shapes) {
    folders.push_back(fs::path(s.source_path).parent_path().filename().string());
    const std::string prefix = s.name.substr(0, s.name.rfind('_'));
    prefixes.push_back(s.name.find('_') != std::string::npos && parse_category(prefix) ? prefix : "");
  }
  if (usable(folders)) return folders;
  if (usable(prefixes)) return prefixes;
  return {};
}

DrawList store_heatmap(const storage::StoreReader& reader, int width, int height, std::string& ordering) {
  if (reader.pairs_committed() == 0)
    throw NotFound("store " + reader.dir().string() + " has no computed pairs yet (run `topomorph allpairs` into it first)");
  const std::uint32_t n = reader.shape_count();
  std::vector<double> values(static_cast<std::size_t>(n) * n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto row = reader.distance_row(i);
    std::copy(row.begin(), row.end(), values.begin() + static_cast<std::ptrdiff_t>(i) * n);
  }
  const DistanceMatrix d(n, std::move(values));
  HeatmapPictureOptions options{.width = width, .height = height};
  const auto& manifest = reader.manifest();
  for (const auto& s : manifest.shapes) options.names.push_back(s.name);
  options.groups = known_categories(manifest);
  ordering = options.groups.empty() ? "cluster" : "category";
  options.title = fmt::format("correspondence distances: {} shapes, {} pairs of {}, method {}, ordered by {}", n,
                              reader.pairs_committed(), reader.pair_total(), manifest.method, ordering);
  return heatmap_picture(d, heatmap_order(d, options.groups), options);
}

DrawList store_map(const storage::AnalysisReader& analysis, const storage::AllPairsManifest& manifest, int width, int height) {
  const storage::EmbeddingRecord& e = analysis.embedding();
  const std::uint32_t n = analysis.shape_count();
  if (!analysis.manifest().has(storage::schema::kAnalysisEmbedding) || e.points.size() != 2 * static_cast<std::size_t>(n) ||
      n == 0)
    throw MissingInput(
        fmt::format("the analysis of this store holds no exploration map (run `topomorph analyze RESULTS "
                    "--embedding`; it has: {})",
                    analysis.manifest().analyses.empty() ? std::string("nothing")
                                                         : fmt::format("{}", fmt::join(analysis.manifest().analyses, ", "))));
  if (manifest.shapes.size() != n)
    throw StoreError(
        fmt::format("the analysis holds {} shapes, the store {}: rerun `topomorph analyze`", n, manifest.shapes.size()));
  std::vector<StructureGraph> shapes;
  shapes.reserve(n);
  for (const auto& s : manifest.shapes) shapes.push_back(storage::parse_native_graph(s.graph_json, s.name));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& row : e.edges) edges.emplace_back(row.a, row.b);

  ExplorationMapOptions options{.width = width, .height = height};
  options.names = analysis.shapes().names;
  const storage::ShapeClusterRecord& clusters = analysis.clusters();
  const std::vector<std::uint32_t>& category = analysis.shapes().category;
  std::string framed_by = "none";
  if (clusters.count > 0 && clusters.cluster.size() == n) {
    options.groups = clusters.cluster;
    framed_by = fmt::format("shape cluster ({})", clusters.count);
  } else if (category.size() == n &&
             std::none_of(category.begin(), category.end(), [](std::uint32_t c) { return c == storage::schema::kNoCategory; })) {
    options.groups = category;
    framed_by = "category";
  }
  options.medoids = analysis.k_medoids().medoids;
  options.title = fmt::format("exploration map: {} shapes, method {}, distance {}", n, analysis.manifest().method,
                              analysis.manifest().distance);
  options.caption.push_back(
      fmt::format("classical MDS, stress {:.4f}; {} of {} Delaunay edges kept{}; frames coloured by {}; "
                  "{} k-medoids framed black",
                  e.stress, e.edges.size(), e.delaunay_edges,
                  std::isfinite(e.edge_threshold) ? fmt::format(" (distance <= {:.4g})", e.edge_threshold) : std::string(),
                  framed_by, options.medoids.size()));
  return exploration_map_picture(e.points, edges, shapes, options);
}

}  // namespace topomorph::engine
