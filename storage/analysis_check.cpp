// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the analysis part of `store check`.
#include "storage/analysis_check.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <map>
#include <span>

#include "core/collection/collection_distance.h"
#include "core/common/errors.h"
#include "storage/allpairs_manifest.h"
#include "storage/analysis_store.h"
#include "storage/file_util.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"
#include "storage/store_reader.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxReported = 5;  ///< problems of one kind listed before "and more"

/// Collects problems, listing at most kMaxReported of each kind.
class Problems {
 public:
  explicit Problems(std::vector<std::string>& out) : out_(out) {}
  void add(const std::string& kind, const std::string& what) {
    const std::size_t seen = ++count_[kind];
    if (seen <= kMaxReported) out_.push_back("analysis: " + what);
    if (seen == kMaxReported + 1) out_.push_back("analysis: more of the kind above (" + kind + ") left out");
  }

 private:
  std::vector<std::string>& out_;
  std::map<std::string, std::size_t> count_;
};

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void check_layout(const AnalysisReader& a, const AllPairsManifest& store, Problems& p) {
  const AnalysisManifest& m = a.manifest();
  const std::uint32_t n = m.shape_count;
  const AnalysisShapes& shapes = a.shapes();
  for (std::uint32_t i = 0; i < n; ++i) {
    if (shapes.names[i] != store.shapes[i].name)
      p.add("shapes", fmt::format("shape {} is '{}', the store's is '{}'", i, shapes.names[i], store.shapes[i].name));
    if (shapes.category[i] != schema::kNoCategory && shapes.category[i] >= shapes.category_names.size())
      p.add("shapes", fmt::format("shape {} has category {} of {}", i, shapes.category[i], shapes.category_names.size()));
  }
  const auto category_ok = [&](std::uint32_t c) { return c == schema::kNoCategory || c < shapes.category_names.size(); };
  for (const auto& r : a.retrieval())
    if (!category_ok(r.category) || !parse_collection_distance(std::string(r.distance, strnlen(r.distance, sizeof r.distance))))
      p.add("retrieval", "a retrieval row names an unknown category or distance");

  if (m.has(schema::kAnalysisClusters)) {
    const ShapeClusterRecord& c = a.clusters();
    if (c.cluster.size() != n) p.add("clusters", "/clusters/cluster does not hold one entry per shape");
    for (std::uint32_t x : c.cluster)
      if (x >= c.count) p.add("clusters", fmt::format("cluster id {} of {} clusters", x, c.count));
    if (c.dendrogram.size() != (n == 0 ? 0 : n - 1)) p.add("clusters", "the dendrogram does not have n − 1 merges");
    for (std::size_t t = 0; t < c.dendrogram.size(); ++t)
      if (!(c.dendrogram[t].a < c.dendrogram[t].b && c.dendrogram[t].b < n + t))
        p.add("clusters", fmt::format("dendrogram merge {} joins clusters that do not exist yet", t));
  }
  if (m.has(schema::kAnalysisMedoids)) {
    for (const auto& r : a.medoids()) {
      const bool group_ok = r.set == static_cast<std::uint8_t>(schema::MedoidSet::All) ? r.group == 0
                            : r.set == static_cast<std::uint8_t>(schema::MedoidSet::Category)
                                ? r.group < shapes.category_names.size()
                            : r.set == static_cast<std::uint8_t>(schema::MedoidSet::Cluster) ? r.group < a.clusters().count
                                                                                             : false;
      if (!group_ok || r.shape >= n || r.members == 0 || r.members > n || r.missing >= r.members)
        p.add("medoids", fmt::format("medoid row (set {}, group {}, shape {}) is out of range", r.set, r.group, r.shape));
      else if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::Category) && shapes.category[r.shape] != r.group)
        p.add("medoids", fmt::format("the medoid of category {} is shape {} of another category", r.group, r.shape));
      else if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::Cluster) && a.clusters().cluster[r.shape] != r.group)
        p.add("medoids", fmt::format("the medoid of cluster {} is shape {} of another cluster", r.group, r.shape));
    }
    const KMedoidsRecord& k = a.k_medoids();
    for (std::size_t x = 0; x < k.medoids.size(); ++x)
      if (k.medoids[x] >= n || (x > 0 && k.medoids[x] <= k.medoids[x - 1]))
        p.add("k-medoids", "the k-medoids are not ascending shape ids");
    if (k.assignment.size() != n) p.add("k-medoids", "/medoids/k_assignment does not hold one entry per shape");
    for (std::uint32_t x : k.assignment)
      if (x >= k.medoids.size()) p.add("k-medoids", fmt::format("assignment {} of {} medoids", x, k.medoids.size()));
  }
  if (m.has(schema::kAnalysisParts)) {
    const PartClassRecord& parts = a.parts();
    std::uint64_t nodes = 0;
    if (parts.shape_offsets.size() != n + 1) {
      p.add("parts", "/parts/shape_offsets does not hold n + 1 offsets");
    } else {
      for (std::uint32_t s = 0; s < n; ++s)
        if (parts.shape_offsets[s] != nodes || parts.shape_offsets[s + 1] - parts.shape_offsets[s] != store.shapes[s].part_count)
          p.add("parts", fmt::format("shape {} does not own its {} parts in /parts/class", s, store.shapes[s].part_count));
        else
          nodes += store.shapes[s].part_count;
    }
    if (parts.part_class.size() != nodes) p.add("parts", "/parts/class does not hold one class per part");
    std::uint64_t classes = 0;
    for (const auto& set : parts.sets) {
      if (set.class_begin != classes || !category_ok(set.category)) p.add("parts", "part sets' classes are not contiguous");
      classes += set.classes;
    }
    for (std::uint32_t c : parts.part_class)
      if (c >= classes) p.add("parts", fmt::format("part class {} of {}", c, classes));
    for (const auto& r : parts.scores)
      if (!category_ok(r.category)) p.add("parts", "a part score row names an unknown category");
  }
  if (m.has(schema::kAnalysisEmbedding)) {
    const EmbeddingRecord& e = a.embedding();
    if (e.points.size() != 2 * std::size_t{n}) p.add("embedding", "/embedding/points is not n × 2");
    for (double x : e.points)
      if (!std::isfinite(x)) p.add("embedding", "an embedded point is not finite");
    if (e.representative.size() != n) p.add("embedding", "/embedding/representative does not hold one entry per shape");
    for (std::size_t k = 0; k < e.edges.size(); ++k) {
      const auto& r = e.edges[k];
      if (!(r.a < r.b && r.b < n) || (k > 0 && !(e.edges[k - 1].a < r.a || (e.edges[k - 1].a == r.a && e.edges[k - 1].b < r.b))))
        p.add("embedding", fmt::format("map edge ({}, {}) out of range or order", r.a, r.b));
      else if (!(r.distance <= e.edge_threshold))
        p.add("embedding", fmt::format("map edge ({}, {}) above the threshold", r.a, r.b));
    }
  }
  if (m.has(schema::kAnalysisTransitive)) {
    std::uint64_t rows = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t last = i;
      for (const TransitiveRecord& t : a.transitive_row(i)) {
        ++rows;
        const auto& r = t.row;
        if (!(r.target > last && r.target < n))
          p.add("transitive", fmt::format("pair ({}, {}) out of order", r.source, r.target));
        last = r.target;
        if (r.hops < 2 || r.hops > a.transitive_summary().max_hops || t.path.front() != r.source || t.path.back() != r.target)
          p.add("transitive", fmt::format("the path of pair ({}, {}) does not run from source to target in 2 .. {} hops",
                                          r.source, r.target, a.transitive_summary().max_hops));
        for (std::uint32_t s : t.path)
          if (s >= n) p.add("transitive", fmt::format("the path of pair ({}, {}) names shape {}", r.source, r.target, s));
        for (const auto& [x, y] : t.part_pairs)
          if (x.value >= store.shapes[r.source].part_count || y.value >= store.shapes[r.target].part_count)
            p.add("transitive", fmt::format("pair ({}, {}): composed part pair ({}, {}) names a part the shapes do not have",
                                            r.source, r.target, x.value, y.value));
        if (!(r.cost >= 0.0))
          p.add("transitive", fmt::format("pair ({}, {}): path cost {} is not ≥ 0", r.source, r.target, r.cost));
      }
    }
    if (rows != a.transitive_summary().pairs_chosen) p.add("transitive", "pairs_chosen differs from the rows stored");
  }
}

/// The distance matrix and the uncovered shares against the store's pairs, row by row.
void check_against_store(const AnalysisReader& a, const StoreReader& store, bool stale, Problems& p) {
  const AnalysisManifest& m = a.manifest();
  const auto kind = parse_collection_distance(m.distance);
  if (!kind) {
    p.add("distance", "unknown distance '" + m.distance + "'");
    return;
  }
  const CollectionDistanceOptions options{.kind = *kind, .uncovered_weight = a.uncovered_weight()};
  const std::uint32_t n = m.shape_count;
  // Both directions of a pair enter its checks: the two matrices are read whole (16n² bytes).
  std::vector<double> distances, shares;
  distances.reserve(std::size_t{n} * n);
  shares.reserve(std::size_t{n} * n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::vector<double> d = a.distance_row(i), u = a.uncovered_row(i);
    distances.insert(distances.end(), d.begin(), d.end());
    shares.insert(shares.end(), u.begin(), u.end());
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::span<const double> d(distances.data() + std::size_t{i} * n, n);
    const std::span<const double> u(shares.data() + std::size_t{i} * n, n);
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (!same(d[j], distances[std::size_t{j} * n + i]) || std::isnan(u[j]) != std::isnan(shares[std::size_t{j} * n + i]))
        p.add("symmetry", fmt::format("pair ({}, {}) differs from pair ({}, {})", i, j, j, i));
    if (d[i] != 0.0 || u[i] != 0.0) p.add("diagonal", fmt::format("diagonal entry {} is not 0", i));
    std::vector<bool> seen(n, false);
    for (const PairRecord& r : store.row_pairs(i)) {
      seen[r.target] = true;
      const std::uint32_t j = r.target;
      if (!r.ok) {
        if (!std::isnan(d[j]) || !std::isnan(u[j]))
          p.add("distance", fmt::format("pair ({}, {}) failed but has a distance", i, j));
        continue;
      }
      if (std::isnan(d[j])) {
        if (!stale) p.add("distance", fmt::format("pair ({}, {}) is in the store but has no distance", i, j));
        continue;
      }
      const double u_ji = shares[std::size_t{j} * n + i];
      const double want = collection_distance({r.energy, r.energy_forward, r.energy_backward, u[j], u_ji}, options);
      if (!same(d[j], want))
        p.add("distance", fmt::format("pair ({}, {}): distance {} but the stored energies and shares give {}", i, j, d[j], want));
      if (!(u[j] >= 0.0 && u[j] <= 1.0 && u_ji >= 0.0 && u_ji <= 1.0))
        p.add("uncovered", fmt::format("pair ({}, {}): an uncovered share outside [0, 1]", i, j));
    }
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (!seen[j] && !std::isnan(d[j]))
        p.add("distance", fmt::format("pair ({}, {}) has a distance but no record in the store", i, j));
  }
}

}  // namespace

AnalysisCheck check_analysis(const fs::path& results_dir) {
  AnalysisCheck check;
  const AllPairsManifest store = read_allpairs_manifest(results_dir);
  const fs::path dir = results_dir / schema::kAnalysisDir;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return check;
  check.present = true;
  Problems p(check.problems);
  if (!fs::exists(dir / schema::kAnalysisFile, ec)) {
    p.add("file", "analysis/ holds no analysis.h5 (a first run stopped before publishing); rerun `topomorph analyze`");
    return check;
  }
  std::unique_ptr<AnalysisReader> reader;
  try {
    reader = AnalysisReader::open(results_dir);
  } catch (const Error& e) {
    p.add("file", e.what());
    return check;
  }
  const AnalysisManifest& m = reader->manifest();
  try {
    const std::string text = read_file(dir / schema::kManifestFile);
    if (text != format_analysis_manifest(m))
      p.add("manifest",
            "analysis/manifest.json differs from analysis.h5's own copy (a rerun stopped between publishing and "
            "rewriting it); rerun `topomorph analyze`");
  } catch (const Error& e) {
    p.add("manifest", e.what());
  }
  if (m.collection_fingerprint != store.fingerprint() || m.allpairs_run_fingerprint != store.run_fingerprint() ||
      m.shape_count != store.shapes.size()) {
    p.add("identity",
          fmt::format("computed from another run ({} shapes, collection {}, run {}), the store holds {} ({})", m.shape_count,
                      m.collection_fingerprint, m.allpairs_run_fingerprint, store.description(), store.run_fingerprint()));
    return check;
  }
  const auto store_reader = StoreReader::open(results_dir, {.verify_results = true, .skip_damaged_batches = true});
  const Journal journal = read_journal(results_dir / schema::kJournalFile);
  const JournalEntry* sealed = store_reader->has_results() ? last_publish(journal, schema::kResultsFile) : nullptr;
  const std::string results_hash = sealed != nullptr ? sealed->hash : "";
  const bool stale = results_hash != m.source_results_hash || store_reader->pairs_committed() != m.source_pairs;
  if (stale)
    check.notes.push_back(
        fmt::format("analysis was computed from {} pairs{}, the store now serves {}{}; rerun `topomorph analyze`", m.source_pairs,
                    m.source_results_hash.empty() ? "" : " (results.h5 " + m.source_results_hash + ")",
                    store_reader->pairs_committed(), results_hash.empty() ? "" : " (results.h5 " + results_hash + ")"));
  try {
    check_layout(*reader, store, p);
    check_against_store(*reader, *store_reader, stale, p);
  } catch (const Error& e) {
    p.add("file", e.what());
  }
  return check;
}

}  // namespace topomorph::storage
