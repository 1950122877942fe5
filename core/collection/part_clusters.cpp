// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Markov clustering of the part graph.
#include "core/collection/part_clusters.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "core/common/errors.h"

namespace topomorph {
namespace {

// A sparse column-stochastic matrix, column by column; each column's entries ascending by row.
struct Entry {
  std::uint32_t row;
  double value;
};
using Columns = std::vector<std::vector<Entry>>;

void normalise(std::vector<Entry>& column) {
  double sum = 0.0;
  for (const Entry& e : column) sum += e.value;
  if (sum > 0.0)
    for (Entry& e : column) e.value /= sum;
}

// Keeps the `keep` largest entries of `candidates` (ties: lower row) as an exactly sized column in
// row order, renormalised; an empty column keeps the node's own flow.
void select_into(std::vector<Entry>& candidates, std::size_t keep, std::uint32_t self, std::vector<Entry>& column) {
  if (candidates.size() > keep) {
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(keep), candidates.end(),
                      [](const Entry& x, const Entry& y) { return x.value > y.value || (x.value == y.value && x.row < y.row); });
    candidates.resize(keep);
  }
  if (candidates.empty()) candidates.push_back({self, 1.0});
  std::sort(candidates.begin(), candidates.end(), [](const Entry& x, const Entry& y) { return x.row < y.row; });
  column.assign(candidates.begin(), candidates.end());  // exact size: the scratch's capacity stays behind
  normalise(column);
}

Columns flow_matrix(const PartGraph& g, const MarkovClusteringOptions& o) {
  const double self_loop = o.self_loop;
  const std::size_t nodes = g.node_count();
  Columns m(nodes);
  for (std::size_t u = 0; u < nodes; ++u) {
    double strongest = 0.0;
    for (std::size_t k = g.link_offsets[u]; k < g.link_offsets[u + 1]; ++k) strongest = std::max(strongest, g.weights[k]);
    const double loop = strongest > 0.0 ? self_loop * strongest : 1.0;
    std::vector<Entry>& column = m[u];
    bool placed = false;
    for (std::size_t k = g.link_offsets[u]; k < g.link_offsets[u + 1]; ++k) {
      if (!placed && g.links[k] > u) {
        if (loop > 0.0) column.push_back({static_cast<std::uint32_t>(u), loop});
        placed = true;
      }
      column.push_back({g.links[k], g.weights[k]});
    }
    if (!placed && loop > 0.0) column.push_back({static_cast<std::uint32_t>(u), loop});
    // A hub (a part many others keep as a strong link) would make every expansion through it cost
    // its degree; its column keeps the strongest entries only, like every expanded column.
    std::vector<Entry> candidates = column;
    select_into(candidates, o.max_entries, static_cast<std::uint32_t>(u), column);
  }
  return m;
}

// (M · M) column by column, with a dense accumulator over the rows touched, pruned as it goes.
Columns expand(const Columns& m, std::vector<double>& acc, std::vector<std::uint32_t>& touched, std::vector<Entry>& candidates,
               const MarkovClusteringOptions& o) {
  Columns out(m.size());
  for (std::size_t j = 0; j < m.size(); ++j) {
    touched.clear();
    for (const Entry& via : m[j])
      for (const Entry& e : m[via.row]) {
        if (acc[e.row] == 0.0) touched.push_back(e.row);
        acc[e.row] += e.value * via.value;
      }
    candidates.clear();
    for (std::uint32_t r : touched) {
      if (acc[r] >= o.prune_below) candidates.push_back({r, acc[r]});
      acc[r] = 0.0;
    }
    select_into(candidates, o.max_entries, static_cast<std::uint32_t>(j), out[j]);
  }
  return out;
}

void inflate(Columns& m, double r) {
  for (auto& column : m) {
    for (Entry& e : column) e.value = std::pow(e.value, r);
    normalise(column);
  }
}

double largest_change(const Columns& a, const Columns& b) {
  double change = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) {
    std::size_t p = 0, q = 0;
    const auto& x = a[j];
    const auto& y = b[j];
    while (p < x.size() || q < y.size()) {
      if (q == y.size() || (p < x.size() && x[p].row < y[q].row)) {
        change = std::max(change, x[p++].value);
      } else if (p == x.size() || y[q].row < x[p].row) {
        change = std::max(change, y[q++].value);
      } else {
        change = std::max(change, std::abs(x[p++].value - y[q++].value));
      }
    }
  }
  return change;
}

std::size_t find(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

PartClusters cluster_parts(const PartGraph& graph, const MarkovClusteringOptions& options) {
  TOPOMORPH_CHECK(options.inflation > 1.0,
                  "cluster_parts: inflation must be > 1 (got " + std::to_string(options.inflation) + ")");
  TOPOMORPH_CHECK(options.self_loop >= 0.0, "cluster_parts: self_loop must be ≥ 0");
  TOPOMORPH_CHECK(options.prune_below >= 0.0 && options.prune_below < 1.0, "cluster_parts: prune_below must be in [0, 1)");
  TOPOMORPH_CHECK(options.max_entries > 0, "cluster_parts: max_entries must be at least 1");
  const std::size_t nodes = graph.node_count();
  PartClusters out;
  Columns m = flow_matrix(graph, options);
  std::vector<double> acc(nodes, 0.0);
  std::vector<std::uint32_t> touched;
  std::vector<Entry> candidates;
  while (out.iterations < options.max_iterations) {
    Columns next = expand(m, acc, touched, candidates, options);
    inflate(next, options.inflation);
    ++out.iterations;
    const double change = largest_change(m, next);
    m = std::move(next);
    if (change <= options.tolerance) {
      out.converged = true;
      break;
    }
  }
  // Interpretation: node j belongs with every row carrying its flow; classes are the connected groups.
  std::vector<std::size_t> parent(nodes);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  for (std::size_t j = 0; j < nodes; ++j)
    for (const Entry& e : m[j]) {
      if (e.value < options.prune_below) continue;
      const std::size_t a = find(parent, j), b = find(parent, e.row);
      parent[std::max(a, b)] = std::min(a, b);
    }
  out.cluster.assign(nodes, 0);
  std::vector<std::size_t> id(nodes, nodes);
  for (std::size_t j = 0; j < nodes; ++j) {
    const std::size_t r = find(parent, j);
    if (id[r] == nodes) id[r] = out.count++;
    out.cluster[j] = id[r];
  }
  return out;
}

}  // namespace topomorph
