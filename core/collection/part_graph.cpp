// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the co-analysis part graph and its streaming builder.
#include "core/collection/part_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "core/common/errors.h"
#include "core/common/rng.h"

namespace topomorph {
namespace {

std::size_t pair_slot(std::size_t a, std::size_t b, std::size_t n) {
  if (a > b) std::swap(a, b);
  return a * n - a * (a + 1) / 2 + (b - a - 1);
}

std::string pair_name(std::size_t a, std::size_t b) { return "(" + std::to_string(a) + ", " + std::to_string(b) + ")"; }

// The same value from either end of a link.
std::uint64_t link_hash(std::size_t u, std::size_t v) {
  return mix64((static_cast<std::uint64_t>(std::min(u, v)) << 32) ^ std::max(u, v));
}

}  // namespace

std::size_t PartGraph::shape_of(std::size_t node) const {
  const auto it = std::upper_bound(shape_offsets.begin(), shape_offsets.end(), node);
  return static_cast<std::size_t>(it - shape_offsets.begin()) - 1;
}

PartGraphBuilder::PartGraphBuilder(const std::vector<std::size_t>& part_counts, const PartGraphOptions& options)
    : options_(options) {
  TOPOMORPH_CHECK(options.links_per_part > 0, "PartGraphBuilder: links_per_part must be at least 1");
  shape_offsets_.reserve(part_counts.size() + 1);
  shape_offsets_.push_back(0);
  for (std::size_t c : part_counts) shape_offsets_.push_back(shape_offsets_.back() + c);
  TOPOMORPH_CHECK(shape_offsets_.back() < std::numeric_limits<std::uint32_t>::max(),
                  "PartGraphBuilder: " + std::to_string(shape_offsets_.back()) + " parts exceed the 2^32 - 1 node limit");
  kept_.resize(shape_offsets_.back());
  const std::size_t n = part_counts.size();
  added_.assign(n < 2 ? 0 : n * (n - 1) / 2, false);
}

void PartGraphBuilder::offer(std::size_t node, Link link) {
  // Heap order: the weakest kept link on top. Equal weights are ordered by a hash of the link, not
  // by index: with many equal weights an index order would make every part keep its links to the
  // same low-numbered shapes, turning their parts into hubs of thousands of links.
  const auto stronger = [node](const Link& x, const Link& y) {
    if (x.weight != y.weight) return x.weight > y.weight;
    const std::uint64_t hx = link_hash(node, x.other), hy = link_hash(node, y.other);
    return hx != hy ? hx < hy : x.other < y.other;
  };
  std::vector<Link>& heap = kept_[node];
  if (heap.size() < options_.links_per_part) {
    heap.push_back(link);
    std::push_heap(heap.begin(), heap.end(), stronger);
  } else if (stronger(link, heap.front())) {
    std::pop_heap(heap.begin(), heap.end(), stronger);
    heap.back() = link;
    std::push_heap(heap.begin(), heap.end(), stronger);
  }
}

void PartGraphBuilder::add_pair(std::size_t a, std::size_t b, std::span<const PartPair> pairs, double weight) {
  const std::size_t n = shape_offsets_.size() - 1;
  if (a >= n || b >= n)
    throw InvalidInput("PartGraphBuilder::add_pair: pair " + pair_name(a, b) + " outside the " + std::to_string(n) + " shapes");
  if (a == b) throw InvalidInput("PartGraphBuilder::add_pair: pair " + pair_name(a, b) + " joins a shape to itself");
  if (!(std::isfinite(weight) && weight > 0.0))
    throw InvalidInput("PartGraphBuilder::add_pair: pair " + pair_name(a, b) + " has weight " + std::to_string(weight) +
                       " (must be finite and > 0)");
  const std::size_t slot = pair_slot(a, b, n);
  if (added_[slot]) throw InvalidInput("PartGraphBuilder::add_pair: pair " + pair_name(a, b) + " was added before");
  const std::size_t parts_a = shape_offsets_[a + 1] - shape_offsets_[a], parts_b = shape_offsets_[b + 1] - shape_offsets_[b];
  std::vector<PartPair> unique(pairs.begin(), pairs.end());
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  std::vector<std::size_t> degree_a(parts_a, 0), degree_b(parts_b, 0);
  for (const auto& [p, q] : unique) {
    if (!p.is_valid() || p.index() >= parts_a || !q.is_valid() || q.index() >= parts_b)
      throw InvalidInput("PartGraphBuilder::add_pair: pair " + pair_name(a, b) + " names part (" + std::to_string(p.value) +
                         ", " + std::to_string(q.value) + ") outside shapes of " + std::to_string(parts_a) + " and " +
                         std::to_string(parts_b) + " parts");
    ++degree_a[p.index()];
    ++degree_b[q.index()];
  }
  added_[slot] = true;
  ++pairs_added_;
  links_streamed_ += unique.size();
  for (const auto& [p, q] : unique) {
    const double w = weight / std::sqrt(static_cast<double>(degree_a[p.index()] * degree_b[q.index()]));
    const auto u = static_cast<std::uint32_t>(shape_offsets_[a] + p.index()),
               v = static_cast<std::uint32_t>(shape_offsets_[b] + q.index());
    offer(u, {w, v});
    offer(v, {w, u});
  }
}

PartGraph PartGraphBuilder::build() {
  std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> edges;  // (u, v, w), u < v
  for (std::size_t u = 0; u < kept_.size(); ++u)
    for (const Link& l : kept_[u])
      edges.emplace_back(std::min<std::uint32_t>(static_cast<std::uint32_t>(u), l.other),
                         std::max<std::uint32_t>(static_cast<std::uint32_t>(u), l.other), l.weight);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const auto& x, const auto& y) {
                            return std::get<0>(x) == std::get<0>(y) && std::get<1>(x) == std::get<1>(y);
                          }),
              edges.end());
  PartGraph g;
  g.shape_offsets = shape_offsets_;
  const std::size_t nodes = kept_.size();
  std::vector<std::size_t> degree(nodes, 0);
  for (const auto& [u, v, w] : edges) {
    ++degree[u];
    ++degree[v];
  }
  g.link_offsets.assign(nodes + 1, 0);
  for (std::size_t u = 0; u < nodes; ++u) g.link_offsets[u + 1] = g.link_offsets[u] + degree[u];
  g.links.resize(g.link_offsets.back());
  g.weights.resize(g.link_offsets.back());
  std::vector<std::size_t> fill(g.link_offsets.begin(), g.link_offsets.end() - 1);
  for (const auto& [u, v, w] : edges) {
    g.links[fill[u]] = v;
    g.weights[fill[u]++] = w;
    g.links[fill[v]] = u;
    g.weights[fill[v]++] = w;
  }
  std::vector<std::pair<std::uint32_t, double>> row;
  for (std::size_t u = 0; u < nodes; ++u) {
    const std::size_t begin = g.link_offsets[u], end = g.link_offsets[u + 1];
    row.clear();
    for (std::size_t k = begin; k < end; ++k) row.emplace_back(g.links[k], g.weights[k]);
    std::sort(row.begin(), row.end());
    for (std::size_t k = begin; k < end; ++k) std::tie(g.links[k], g.weights[k]) = row[k - begin];
  }
  kept_.clear();
  added_.clear();
  shape_offsets_.assign(1, 0);
  return g;
}

}  // namespace topomorph
