// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: average-linkage clustering by the nearest-neighbour chain, cut by silhouette.
#include "core/collection/shape_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

// Lower triangle of the working distances between the current clusters, indexed by slots (a cluster
// lives in the slot of one of its shapes).
class Condensed {
 public:
  Condensed(const DistanceMatrix& d, double fill) : n_(d.size()), v_(n_ < 2 ? 0 : n_ * (n_ - 1) / 2) {
    for (std::size_t i = 1; i < n_; ++i)
      for (std::size_t j = 0; j < i; ++j) {
        const double x = d(i, j);
        v_[index(i, j)] = std::isnan(x) ? fill : x;
      }
  }
  [[nodiscard]] double get(std::size_t i, std::size_t j) const { return v_[i > j ? index(i, j) : index(j, i)]; }
  void put(std::size_t i, std::size_t j, double x) { v_[i > j ? index(i, j) : index(j, i)] = x; }

 private:
  [[nodiscard]] static std::size_t index(std::size_t i, std::size_t j) { return i * (i - 1) / 2 + j; }  // i > j
  std::size_t n_;
  std::vector<double> v_;
};

// A merge found by the chain, between two shapes representing the merged clusters.
struct RawMerge {
  std::size_t rep_a, rep_b;
  double height;
};

// Nearest-neighbour chain for average linkage (Müllner 2011, Fig. "NN-chain-linkage"): follow nearest
// neighbours until two clusters are each other's nearest, merge them, continue from the chain's rest.
std::vector<RawMerge> nn_chain(const DistanceMatrix& d, double fill) {
  const std::size_t n = d.size();
  Condensed work(d, fill);
  std::vector<bool> active(n, true);
  std::vector<std::size_t> size(n, 1);
  std::vector<double> formed_at(n, 0.0);  // height at which the slot's cluster was formed
  std::vector<std::size_t> chain;
  std::vector<RawMerge> merges;
  merges.reserve(n > 0 ? n - 1 : 0);
  std::size_t remaining = n;
  while (remaining > 1) {
    if (chain.empty()) {
      std::size_t first = 0;
      while (!active[first]) ++first;
      chain.push_back(first);
    }
    const std::size_t a = chain.back();
    const std::size_t previous = chain.size() > 1 ? chain[chain.size() - 2] : n;
    std::size_t b = previous;
    double best = previous < n ? work.get(a, previous) : std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n; ++c) {
      if (!active[c] || c == a) continue;
      const double x = work.get(a, c);
      if (x < best || (x == best && b != previous && c < b)) {
        best = x;
        b = c;
      }
    }
    if (b != previous) {
      chain.push_back(b);
      continue;
    }
    chain.pop_back();
    chain.pop_back();
    // Merge a and b into the lower slot; the Lance-Williams update of average linkage weighs each
    // side by its size.
    const std::size_t keep = std::min(a, b), drop = std::max(a, b);
    const double height = std::max({best, formed_at[a], formed_at[b]});
    merges.push_back({keep, drop, height});
    const double sa = static_cast<double>(size[keep]), sb = static_cast<double>(size[drop]);
    for (std::size_t c = 0; c < n; ++c) {
      if (!active[c] || c == keep || c == drop) continue;
      work.put(keep, c, (sa * work.get(keep, c) + sb * work.get(drop, c)) / (sa + sb));
    }
    active[drop] = false;
    size[keep] += size[drop];
    formed_at[keep] = height;
    --remaining;
  }
  return merges;
}

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  std::vector<std::size_t> parent;
};

// The partition after the first `merges_applied` merges (sorted by height), clusters numbered by
// their smallest shape.
std::vector<std::size_t> partition(const std::vector<RawMerge>& sorted, std::size_t n, std::size_t merges_applied) {
  UnionFind uf(n);
  for (std::size_t t = 0; t < merges_applied; ++t) {
    const std::size_t ra = uf.find(sorted[t].rep_a), rb = uf.find(sorted[t].rep_b);
    uf.parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<std::size_t> id_of_root(n, n), cluster(n);
  std::size_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = uf.find(i);
    if (id_of_root[r] == n) id_of_root[r] = next++;
    cluster[i] = id_of_root[r];
  }
  return cluster;
}

std::vector<DendrogramMerge> dendrogram(const std::vector<RawMerge>& sorted, std::size_t n) {
  UnionFind uf(n);
  std::vector<std::size_t> label(n), size(n, 1);  // per union-find root: its dendrogram id and size
  std::iota(label.begin(), label.end(), std::size_t{0});
  std::vector<DendrogramMerge> out;
  for (std::size_t t = 0; t < sorted.size(); ++t) {
    const std::size_t ra = uf.find(sorted[t].rep_a), rb = uf.find(sorted[t].rep_b);
    const std::size_t root = std::min(ra, rb), other = std::max(ra, rb);
    out.push_back({std::min(label[ra], label[rb]), std::max(label[ra], label[rb]), sorted[t].height, size[ra] + size[rb]});
    uf.parent[other] = root;
    size[root] += size[other];
    label[root] = n + t;
  }
  return out;
}

double silhouette_with_fill(const DistanceMatrix& d, const std::vector<std::size_t>& cluster, std::size_t count, double fill) {
  const std::size_t n = d.size();
  std::vector<std::size_t> members(count, 0);
  for (std::size_t c : cluster) ++members[c];
  if (count <= 1 || count >= n) return 0.0;
  std::vector<double> sums(count);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (members[cluster[i]] == 1) continue;  // s(i) = 0
    std::fill(sums.begin(), sums.end(), 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double x = d(i, j);
      sums[cluster[j]] += std::isnan(x) ? fill : x;
    }
    const double a = sums[cluster[i]] / static_cast<double>(members[cluster[i]] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < count; ++c)
      if (c != cluster[i]) b = std::min(b, sums[c] / static_cast<double>(members[c]));
    const double scale = std::max(a, b);
    total += scale > 0.0 ? (b - a) / scale : 0.0;
  }
  return total / static_cast<double>(n);
}

}  // namespace

double mean_silhouette(const DistanceMatrix& d, const std::vector<std::size_t>& cluster, MissingDistance missing) {
  TOPOMORPH_CHECK(cluster.size() == d.size(), "mean_silhouette: " + std::to_string(cluster.size()) + " cluster ids for " +
                                                  std::to_string(d.size()) + " shapes");
  const std::size_t count = cluster.empty() ? 0 : *std::max_element(cluster.begin(), cluster.end()) + 1;
  std::vector<bool> used(count, false);
  for (std::size_t c : cluster) used[c] = true;
  for (std::size_t c = 0; c < count; ++c)
    if (!used[c]) throw InvalidInput("mean_silhouette: cluster " + std::to_string(c) + " has no member");
  return silhouette_with_fill(d, cluster, count, missing_fill(d, missing));
}

ShapeClusters cluster_shapes(const DistanceMatrix& d, const ShapeClusterOptions& options) {
  const std::size_t n = d.size();
  TOPOMORPH_CHECK(n >= 1, "cluster_shapes: no shapes");
  require_symmetric(d, "cluster_shapes");
  if (options.cut == ClusterCut::Count)
    TOPOMORPH_CHECK(options.count >= 1 && options.count <= n,
                    "cluster_shapes: count " + std::to_string(options.count) + " outside [1, " + std::to_string(n) + "]");
  if (options.cut == ClusterCut::Height)
    TOPOMORPH_CHECK(options.height >= 0.0, "cluster_shapes: height must be ≥ 0 (got " + std::to_string(options.height) + ")");
  if (options.cut == ClusterCut::Silhouette) {
    TOPOMORPH_CHECK(n >= 3, "cluster_shapes: the silhouette cut needs at least 3 shapes (got " + std::to_string(n) + ")");
    TOPOMORPH_CHECK(options.max_clusters >= 2, "cluster_shapes: max_clusters must be at least 2");
  }
  const double fill = missing_fill(d, options.missing);
  std::vector<RawMerge> merges = nn_chain(d, fill);
  std::stable_sort(merges.begin(), merges.end(), [](const RawMerge& x, const RawMerge& y) { return x.height < y.height; });

  ShapeClusters out;
  out.dendrogram = dendrogram(merges, n);
  std::size_t applied = 0;
  if (options.cut == ClusterCut::Count) {
    applied = n - options.count;
  } else if (options.cut == ClusterCut::Height) {
    while (applied < merges.size() && merges[applied].height <= options.height) ++applied;
  } else {
    const std::size_t top = std::min(options.max_clusters, n - 1);
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 2; k <= top; ++k) {
      const double s = silhouette_with_fill(d, partition(merges, n, n - k), k, fill);
      out.silhouette_by_count.emplace_back(k, s);
      if (s > best) {
        best = s;
        applied = n - k;
      }
    }
  }
  out.cluster = partition(merges, n, applied);
  out.count = n - applied;
  out.silhouette = silhouette_with_fill(d, out.cluster, out.count, fill);
  return out;
}

}  // namespace topomorph
