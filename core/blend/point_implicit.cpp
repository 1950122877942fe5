// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: an implicit function of oriented points on a grid.
#include "core/blend/point_implicit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/common/errors.h"

namespace topomorph {
namespace {

// Calls visit(j) for each of node i's up to six face neighbours on an nx × ny × nz grid (x fastest).
template <class Visit>
void for_each_face_neighbour(std::size_t i, std::size_t nx, std::size_t ny, std::size_t nz, const Visit& visit) {
  const std::size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
  if (x > 0) visit(i - 1);
  if (x + 1 < nx) visit(i + 1);
  if (y > 0) visit(i - nx);
  if (y + 1 < ny) visit(i + nx);
  if (z > 0) visit(i - nx * ny);
  if (z + 1 < nz) visit(i + nx * ny);
}

}  // namespace

GridImplicit point_implicit(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                            const PointImplicitOptions& options) {
  TOPOMORPH_CHECK(!points.empty() && points.size() == normals.size(), "point implicit needs as many normals as points (≥ 1)");
  TOPOMORPH_CHECK(options.cell > 0.0 && options.width > 0.0 && std::isfinite(options.cell) && std::isfinite(options.width),
                  "point implicit cell and width must be positive");
  for (std::size_t i = 0; i < points.size(); ++i)
    TOPOMORPH_CHECK(points[i].allFinite() && normals[i].allFinite(), "point implicit input is not finite");
  // The grid follows the points' principal axes: a thin diagonal part (a spoke, a slanted leg)
  // then fills its grid instead of a box of empty nodes around it.
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Mat3 axes;
  for (int a = 0; a < 3; ++a) {
    Vec3 e = eig.eigenvectors().col(2 - a);  // largest variance first
    Eigen::Index big = 0;
    e.cwiseAbs().maxCoeff(&big);
    axes.col(a) = e[big] < 0.0 ? Vec3(-e) : e;  // a fixed sign, whatever the solver returns
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  if (!axes.allFinite() || std::abs(axes.determinant() - 1.0) > 1e-6) axes = Mat3::Identity();
  // Principal axes are arbitrary in the plane of a square-ish part, so the world axes serve when
  // their box is no larger.
  auto box_volume = [&](const Mat3& frame) {
    Box3 b;
    for (const Vec3& p : points) b.extend(frame.transpose() * (p - mean));
    const Vec3 e = b.sizes() + Vec3::Constant(2.0 * options.width);
    return e.x() * e.y() * e.z();
  };
  if (box_volume(Mat3::Identity()) <= box_volume(axes)) axes = Mat3::Identity();
  std::vector<Vec3> local(points.size());
  Box3 box;
  for (std::size_t i = 0; i < points.size(); ++i) {
    local[i] = axes.transpose() * (points[i] - mean);
    box.extend(local[i]);
  }
  const double radius = 2.0 * options.width;
  GridImplicit g;
  g.cell = options.cell;
  g.axes = axes;
  Vec3 origin_local;
  for (;;) {
    const double pad = radius + 2.0 * g.cell;
    origin_local = box.min() - Vec3::Constant(pad);
    std::size_t nodes = 1;
    for (int a = 0; a < 3; ++a) {
      g.dims[static_cast<std::size_t>(a)] = static_cast<std::size_t>(std::ceil((box.sizes()[a] + 2.0 * pad) / g.cell)) + 1;
      nodes *= g.dims[static_cast<std::size_t>(a)];
    }
    if (nodes <= options.max_nodes) break;
    g.cell *= std::cbrt(static_cast<double>(nodes) / static_cast<double>(options.max_nodes)) * 1.01;
  }
  g.origin = mean + axes * origin_local;
  const auto [nx, ny, nz] = g.dims;
  const std::size_t count = nx * ny * nz;
  std::vector<float> num(count, 0.0f), den(count, 0.0f);
  std::vector<float> nearest(count, std::numeric_limits<float>::infinity());
  const double r2 = radius * radius;
  const auto reach = static_cast<std::ptrdiff_t>(std::ceil(radius / g.cell));
  // Calls visit(node, offset node − point, squared distance) for every node within 2σ of point p.
  auto for_each_node = [&](std::size_t p, auto&& visit) {
    const Vec3 q = (local[p] - origin_local) / g.cell;
    std::ptrdiff_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const auto c = static_cast<std::ptrdiff_t>(std::floor(q[a]));
      lo[a] = std::max<std::ptrdiff_t>(0, c - reach + 1);
      hi[a] = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(g.dims[static_cast<std::size_t>(a)]) - 1, c + reach);
    }
    for (std::ptrdiff_t k = lo[2]; k <= hi[2]; ++k) {
      const double dz = static_cast<double>(k) * g.cell + origin_local.z() - local[p].z();
      for (std::ptrdiff_t j = lo[1]; j <= hi[1]; ++j) {
        const double dy = static_cast<double>(j) * g.cell + origin_local.y() - local[p].y();
        const double dyz = dy * dy + dz * dz;
        if (dyz >= r2) continue;
        const std::size_t row = static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + ny * static_cast<std::size_t>(k));
        for (std::ptrdiff_t i = lo[0]; i <= hi[0]; ++i) {
          const double dx = static_cast<double>(i) * g.cell + origin_local.x() - local[p].x();
          const double d2 = dx * dx + dyz;
          if (d2 < r2) visit(row + static_cast<std::size_t>(i), Vec3(dx, dy, dz), d2);
        }
      }
    }
  };
  // Pass 1: each node's distance to its nearest point.
  for (std::size_t p = 0; p < points.size(); ++p)
    for_each_node(
        p, [&](std::size_t node, const Vec3&, double d2) { nearest[node] = std::min(nearest[node], static_cast<float>(d2)); });
  for (float& d : nearest) d = std::sqrt(d);
  // Pass 2, in point order (a fixed summation order): the IMLS sum over the points no more than σ
  // farther than the nearest. Plain IMLS extends each face's plane past its edges (beyond a thin
  // plate's rim the top and bottom samples both read "inside" and outvote the rim's few samples,
  // so the plate would leak outward); restricting the sum to the nearest points' band keeps the
  // rim's verdict there and still averages over a flat region's neighbours.
  const double band = options.width;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const Vec3 n = axes.transpose() * normals[p].normalized();
    if (!n.allFinite()) continue;
    for_each_node(p, [&](std::size_t node, const Vec3& offset, double d2) {
      const double reach_sq = static_cast<double>(nearest[node]) + band;
      if (d2 >= reach_sq * reach_sq) return;  // beyond the nearest band, without a square root
      const double excess = (std::sqrt(d2) - static_cast<double>(nearest[node])) / band;
      const double t = 1.0 - d2 / r2, e = 1.0 - excess * excess;
      const double w = (t * t) * (t * t) * e * e;
      num[node] += static_cast<float>(w * n.dot(offset));
      den[node] += static_cast<float>(w);
    });
  }
  // Reached nodes keep their IMLS value; the rest take the sign of the nearest reached node by a
  // breadth-first sweep seeded in node order (deterministic), at magnitude 2σ.
  constexpr float kReached = 1e-4f;
  const auto far = static_cast<float>(radius);
  g.values.assign(count, 0.0f);
  std::vector<std::uint32_t> queue;
  queue.reserve(count);
  std::vector<std::uint8_t> known(count, 0);
  for (std::size_t i = 0; i < count; ++i)
    if (den[i] > kReached) {
      g.values[i] = num[i] / den[i];
      known[i] = 1;
      queue.push_back(static_cast<std::uint32_t>(i));
    }
  if (queue.empty()) {
    g.values.assign(count, far);
    return g;
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t i = queue[head];
    const float sign = g.values[i] < 0.0f ? -1.0f : 1.0f;
    auto visit = [&](std::size_t j) {
      if (known[j]) return;
      known[j] = 1;
      g.values[j] = sign * far;
      queue.push_back(static_cast<std::uint32_t>(j));
    };
    for_each_face_neighbour(i, nx, ny, nz, visit);
  }
  // Sampling noise leaves specks: small inside pockets away from the part and small outside
  // bubbles within it, each a closed surface of its own that the mesher would chase down to tiny
  // facets. Inside components below 1% of the largest are cleared; outside components that do
  // not reach the grid's outer layer (cavities) are filled — a part is solid.
  {
    std::vector<std::uint32_t> label(count, 0);
    std::vector<std::uint32_t> stack;
    auto flood = [&](std::size_t start, std::uint32_t id, bool inside, bool& touches_outer) {
      std::size_t size = 0;
      stack.assign(1, static_cast<std::uint32_t>(start));
      label[start] = id;
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        ++size;
        const std::size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
        if (x == 0 || y == 0 || z == 0 || x + 1 == nx || y + 1 == ny || z + 1 == nz) touches_outer = true;
        auto visit = [&](std::size_t j) {
          if (label[j] == 0 && (g.values[j] < 0.0f) == inside) {
            label[j] = id;
            stack.push_back(static_cast<std::uint32_t>(j));
          }
        };
        for_each_face_neighbour(i, nx, ny, nz, visit);
      }
      return size;
    };
    std::vector<std::size_t> sizes{0};
    std::vector<std::uint8_t> is_inside{0}, outer{0};
    for (std::size_t i = 0; i < count; ++i)
      if (label[i] == 0) {
        bool touches = false;
        const bool inside = g.values[i] < 0.0f;
        sizes.push_back(flood(i, static_cast<std::uint32_t>(sizes.size()), inside, touches));
        is_inside.push_back(inside ? 1 : 0);
        outer.push_back(touches ? 1 : 0);
      }
    std::size_t largest = 0;
    for (std::size_t c = 1; c < sizes.size(); ++c)
      if (is_inside[c]) largest = std::max(largest, sizes[c]);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t c = label[i];
      if (is_inside[c] && 100 * sizes[c] < largest) g.values[i] = far;
      if (!is_inside[c] && !outer[c]) g.values[i] = -far;
    }
  }
  // One [1 2 1]/4 pass along each axis (a blur of about 0.7 cell): the nearest-point restriction
  // leaves kinks where the nearest sample changes and sharp edges exactly sharp; the mesher needs a
  // surface smooth at the cell scale to finish with a manifold (Poisson rounds there too).
  {
    std::vector<float> tmp(count);
    const std::size_t stride[3] = {1, nx, nx * ny};
    for (int a = 0; a < 3; ++a) {
      const std::size_t n_a = g.dims[static_cast<std::size_t>(a)], st = stride[a];
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t c = (i / st) % n_a;
        const float lo = c > 0 ? g.values[i - st] : g.values[i];
        const float hi = c + 1 < n_a ? g.values[i + st] : g.values[i];
        tmp[i] = 0.25f * lo + 0.5f * g.values[i] + 0.25f * hi;
      }
      g.values.swap(tmp);
    }
  }
  // The outer layer is outside by construction (it lies beyond every point's support); a region
  // that would reach it with an inside sign is cut there, which keeps the surface closed.
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        if (i == 0 || j == 0 || k == 0 || i + 1 == nx || j + 1 == ny || k + 1 == nz) {
          float& v = g.values[i + nx * (j + ny * k)];
          v = std::max(v, far);
        }
  return g;
}

}  // namespace topomorph
