// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: middle paths of parts.
#include "core/ingest/curve_path.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace topomorph {
namespace {

struct Adjacency {
  std::vector<std::vector<std::pair<std::uint32_t, double>>> next;  // neighbour, edge length
};

Adjacency adjacency_of(const CurveSkeleton& s) {
  Adjacency a;
  a.next.resize(s.points.size());
  for (const auto& e : s.edges) {
    if (e[0] == e[1] || e[0] >= s.points.size() || e[1] >= s.points.size()) continue;
    const double len = (s.points[e[0]] - s.points[e[1]]).norm();
    a.next[e[0]].emplace_back(e[1], len);
    a.next[e[1]].emplace_back(e[0], len);
  }
  return a;
}

// Distances and predecessors from `from` (ties broken by index, so the result is deterministic).
std::pair<std::vector<double>, std::vector<std::uint32_t>> dijkstra(const Adjacency& a, std::uint32_t from) {
  const std::size_t n = a.next.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> prev(n, std::numeric_limits<std::uint32_t>::max());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[from] = 0.0;
  queue.emplace(0.0, from);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : a.next[v]) {
      if (d + len < dist[w]) {
        dist[w] = d + len;
        prev[w] = v;
        queue.emplace(dist[w], w);
      }
    }
  }
  return {dist, prev};
}

std::uint32_t farthest(const std::vector<double>& dist) {
  std::uint32_t best = 0;
  for (std::uint32_t i = 0; i < dist.size(); ++i)
    if (std::isfinite(dist[i]) && (dist[i] > dist[best] || !std::isfinite(dist[best]))) best = i;
  return best;
}

bool lower(const Vec3& a, const Vec3& b) {
  if (a.z() != b.z()) return a.z() < b.z();
  if (a.x() != b.x()) return a.x() < b.x();
  return a.y() < b.y();
}

}  // namespace

double path_length(const CurvePath& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.points.size(); ++i) len += (path.points[i] - path.points[i - 1]).norm();
  return len;
}

std::vector<Vec3> resample_path(const CurvePath& path, std::size_t count) {
  const auto& p = path.points;
  count = std::max<std::size_t>(count, 2);
  std::vector<double> at(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) at[i] = at[i - 1] + (p[i] - p[i - 1]).norm();
  const double total = at.back();
  std::vector<Vec3> out;
  out.reserve(count);
  if (!(total > 0.0)) return std::vector<Vec3>(count, p.front());
  std::size_t seg = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(count - 1);
    while (seg + 2 < p.size() && at[seg + 1] < s) ++seg;
    const double span = at[seg + 1] - at[seg];
    const double t = span > 0.0 ? std::clamp((s - at[seg]) / span, 0.0, 1.0) : 0.0;
    out.push_back(p[seg] + t * (p[seg + 1] - p[seg]));
  }
  return out;
}

std::optional<CurvePath> skeleton_path(const CurveSkeleton& skeleton) {
  const Adjacency a = adjacency_of(skeleton);
  const std::size_t n = a.next.size();
  // Connected pieces and their lengths; the longest piece carries the part.
  std::vector<int> piece(n, -1);
  std::vector<double> piece_length;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (piece[s] >= 0 || a.next[s].empty()) continue;
    const int id = static_cast<int>(piece_length.size());
    piece_length.push_back(0.0);
    std::vector<std::uint32_t> stack{s};
    piece[s] = id;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const auto& [w, len] : a.next[v]) {
        if (v < w) piece_length[static_cast<std::size_t>(id)] += len;
        if (piece[w] < 0) {
          piece[w] = id;
          stack.push_back(w);
        }
      }
    }
  }
  if (piece_length.empty()) return std::nullopt;
  const int main = static_cast<int>(std::max_element(piece_length.begin(), piece_length.end()) - piece_length.begin());
  const double main_length = piece_length[static_cast<std::size_t>(main)];

  // Prune dangling branches: what survives is the 2-core of the piece.
  std::vector<int> degree(n, 0);
  std::vector<bool> alive(n, false);
  for (std::uint32_t v = 0; v < n; ++v)
    if (piece[v] == main) {
      alive[v] = true;
      degree[v] = static_cast<int>(a.next[v].size());
    }
  std::vector<std::uint32_t> leaves;
  for (std::uint32_t v = 0; v < n; ++v)
    if (alive[v] && degree[v] <= 1) leaves.push_back(v);
  while (!leaves.empty()) {
    const std::uint32_t v = leaves.back();
    leaves.pop_back();
    if (!alive[v]) continue;
    alive[v] = false;
    for (const auto& [w, len] : a.next[v])
      if (alive[w] && --degree[w] <= 1) leaves.push_back(w);
  }
  std::vector<std::uint32_t> core;
  for (std::uint32_t v = 0; v < n; ++v)
    if (alive[v]) core.push_back(v);
  if (!core.empty()) {
    const bool simple = std::all_of(core.begin(), core.end(), [&](std::uint32_t v) { return degree[v] == 2; });
    double core_length = 0.0;
    for (std::uint32_t v : core)
      for (const auto& [w, len] : a.next[v])
        if (alive[w] && v < w) core_length += len;
    if (simple && core_length >= 0.5 * main_length) {
      std::uint32_t start = core.front();
      for (std::uint32_t v : core)
        if (lower(skeleton.points[v], skeleton.points[start])) start = v;
      std::vector<std::uint32_t> ring;
      for (const auto& [w, len] : a.next[start])
        if (alive[w]) ring.push_back(w);
      std::uint32_t next = ring[0];
      if (ring.size() > 1 && skeleton.points[ring[1]].x() > skeleton.points[ring[0]].x()) next = ring[1];
      CurvePath loop{{skeleton.points[start]}, true};
      std::uint32_t previous = start, current = next;
      while (current != start && loop.points.size() <= core.size()) {
        loop.points.push_back(skeleton.points[current]);
        std::uint32_t following = current;
        for (const auto& [w, len] : a.next[current])
          if (alive[w] && w != previous) {
            following = w;
            break;
          }
        previous = current;
        current = following;
      }
      loop.points.push_back(skeleton.points[start]);
      return loop;
    }
  }

  std::uint32_t seed = 0;
  while (piece[seed] != main) ++seed;
  const std::uint32_t end_a = farthest(dijkstra(a, seed).first);
  const auto [dist, prev] = dijkstra(a, end_a);
  const std::uint32_t end_b = farthest(dist);
  CurvePath path;
  for (std::uint32_t v = end_b; v != std::numeric_limits<std::uint32_t>::max(); v = prev[v])
    path.points.push_back(skeleton.points[v]);
  if (path.points.size() < 2) return std::nullopt;
  return path;
}

CurvePath principal_axis_path(const std::vector<Vec3>& samples, std::size_t slabs) {
  const Vec3 centroid = std::accumulate(samples.begin(), samples.end(), Vec3(Vec3::Zero())) / static_cast<double>(samples.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : samples) cov += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  const Vec3 axis = pca.eigenvectors().col(2);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& p : samples) {
    const double t = (p - centroid).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  // About 40 samples per slab at least, so each centroid is a fair middle.
  slabs = std::clamp<std::size_t>(std::min(slabs, samples.size() / 40), 4, std::max<std::size_t>(slabs, 4));
  std::vector<Vec3> sum(slabs, Vec3::Zero());
  std::vector<std::size_t> count(slabs, 0);
  const double span = hi - lo;
  for (const Vec3& p : samples) {
    const double t = (p - centroid).dot(axis);
    const auto k = span > 0.0 ? std::min(slabs - 1, static_cast<std::size_t>((t - lo) / span * static_cast<double>(slabs))) : 0;
    sum[k] += p;
    ++count[k];
  }
  CurvePath path;
  for (std::size_t k = 0; k < slabs; ++k)
    if (count[k] > 0) path.points.push_back(sum[k] / static_cast<double>(count[k]));
  if (path.points.size() == 1) path.points.push_back(path.points.front());
  // Sparse slabs put their centroids off the middle by chance: two passes of 3-point averaging
  // (ends kept) take the zig-zag out while a real bend stays.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Vec3> smooth = path.points;
    for (std::size_t k = 1; k + 1 < path.points.size(); ++k)
      smooth[k] = (path.points[k - 1] + 2.0 * path.points[k] + path.points[k + 1]) / 4.0;
    path.points = std::move(smooth);
  }
  // The end slabs' centroids sit half a slab inside the tips: move them out onto the extremes.
  path.points.front() += (lo - (path.points.front() - centroid).dot(axis)) * axis;
  path.points.back() += (hi - (path.points.back() - centroid).dot(axis)) * axis;
  if (lower(path.points.back(), path.points.front())) std::reverse(path.points.begin(), path.points.end());
  return path;
}

void extend_path_ends(CurvePath& path, const std::vector<Vec3>& samples) {
  if (path.closed || path.points.size() < 2 || samples.empty()) return;
  const double total = path_length(path);
  if (!(total > 0.0)) return;
  for (int side = 0; side < 2; ++side) {
    std::vector<Vec3>& p = path.points;
    const Vec3 end = side == 0 ? p.front() : p.back();
    // The end tangent over the last tenth of the length.
    Vec3 inner = end;
    double walked = 0.0;
    for (std::size_t k = 1; k < p.size() && walked < 0.1 * total; ++k) {
      const std::size_t i = side == 0 ? k : p.size() - 1 - k, j = side == 0 ? k - 1 : p.size() - k;
      walked += (p[i] - p[j]).norm();
      inner = p[i];
    }
    const Vec3 tangent = (end - inner).normalized();
    if (!tangent.allFinite()) continue;
    std::vector<double> radial;
    for (const Vec3& s : samples) {
      const Vec3 d = s - end;
      const double along = d.dot(tangent);
      if (along > -0.1 * total && along < 0.1 * total) radial.push_back((d - along * tangent).norm());
    }
    if (radial.empty()) continue;
    std::nth_element(radial.begin(), radial.begin() + static_cast<std::ptrdiff_t>(radial.size() / 2), radial.end());
    const double reach = 2.0 * radial[radial.size() / 2];
    double extend = 0.0;
    for (const Vec3& s : samples) {
      const Vec3 d = s - end;
      const double along = d.dot(tangent);
      if (along > extend && (d - along * tangent).norm() <= reach) extend = along;
    }
    if (extend > 0.0) (side == 0 ? p.front() : p.back()) = end + extend * tangent;
  }
}

}  // namespace topomorph
