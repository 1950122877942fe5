// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: contacts from mesh proximity.
#include "core/ingest/detect_contacts.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <numeric>

#include "core/common/errors.h"
#include "core/geometry/cgal/mesh_proximity.h"

namespace topomorph {
namespace {

PartCoord coord_on(const Part& part, const Vec3& p) {
  if (part.is_curve()) return {std::clamp(part.curve().closest_parameter(p), 0.0, 1.0), 0.0};
  const Vec2 uv = part.sheet().closest_parameter(p);
  return {std::clamp(uv.x(), 0.0, 1.0), std::clamp(uv.y(), 0.0, 1.0)};
}

// Single-linkage clusters of points (union-find over pairs closer than `link`), each sorted.
std::vector<std::vector<Vec3>> clusters_of(const std::vector<Vec3>& points, double link) {
  std::vector<std::size_t> parent(points.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double link2 = link * link;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      if ((points[i] - points[j]).squaredNorm() <= link2) {
        const std::size_t a = root(i), b = root(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
  std::vector<std::vector<Vec3>> out;
  std::vector<std::ptrdiff_t> slot(points.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t r = root(i);
    if (slot[r] < 0) {
      slot[r] = static_cast<std::ptrdiff_t>(out.size());
      out.emplace_back();
    }
    out[static_cast<std::size_t>(slot[r])].push_back(points[i]);
  }
  return out;
}

double longest_extent(const Box3& box) { return (box.max() - box.min()).maxCoeff(); }

}  // namespace

std::vector<Contact> detect_contacts(const StructureGraph& graph, const IdVector<PartId, std::vector<Vec3>>& samples,
                                     double diagonal, const DetectContactsOptions& options) {
  TOPOMORPH_CHECK(samples.size() == graph.part_count(), "detect_contacts: one sample set per part is needed");
  TOPOMORPH_CHECK(diagonal > 0.0, "detect_contacts: the shape's diagonal must be positive");
  const double tol = options.tolerance * diagonal;
  std::vector<MeshProximity> proximity;
  std::vector<Box3> box;
  for (const PartId p : graph.parts.ids()) {
    const Part& part = graph.parts[p];
    TOPOMORPH_CHECK(part.mesh && !part.mesh->faces.empty(), "detect_contacts: part '" + part.name + "' has no mesh");
    proximity.emplace_back(*part.mesh);
    box.push_back(part.mesh->bounding_box());
  }
  const auto near_box = [&](const Box3& b, const Vec3& p, double margin) {
    return (p.array() >= b.min().array() - margin).all() && (p.array() <= b.max().array() + margin).all();
  };

  struct Place {
    std::size_t i = 0, j = 0;
    std::vector<Vec3> points;
    Vec3 centre = Vec3::Zero();
    bool keep = true;
  };
  std::vector<Place> found;
  const std::size_t n = graph.part_count();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Box3 grown_i(box[i].min() - Vec3::Constant(tol), box[i].max() + Vec3::Constant(tol));
      if (!grown_i.intersects(box[j])) continue;
      const PartId a(i), b(j);
      // Samples of each part touching the other: within the tolerance of its surface, or inside it.
      std::vector<Vec3> touching;
      for (int side = 0; side < 2; ++side) {
        const PartId from = side == 0 ? a : b;
        const std::size_t other = side == 0 ? j : i;
        for (const Vec3& s : samples[from]) {
          if (!near_box(box[other], s, tol)) continue;
          if (proximity[other].closest(s).distance <= tol || proximity[other].contains(s)) touching.push_back(s);
        }
      }
      if (touching.empty()) continue;
      std::vector<std::vector<Vec3>> places = clusters_of(touching, options.split_distance * tol);
      if (options.drop_hidden && n > 2) {
        std::erase_if(places, [&](const std::vector<Vec3>& place) {
          for (std::size_t k = 0; k < n; ++k) {
            if (k == i || k == j) continue;
            const auto inside = std::count_if(
                place.begin(), place.end(), [&](const Vec3& p) { return near_box(box[k], p, 0.0) && proximity[k].contains(p); });
            if (static_cast<std::size_t>(inside) == place.size()) return true;
          }
          return false;
        });
      }
      // The largest places win; then a stable order by each place's lowest point.
      std::stable_sort(places.begin(), places.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
      if (places.size() > options.max_contacts_per_pair) places.resize(options.max_contacts_per_pair);
      const auto lowest = [](const std::vector<Vec3>& place) {
        Vec3 best = place.front();
        for (const Vec3& p : place)
          if (std::tie(p.z(), p.x(), p.y()) < std::tie(best.z(), best.x(), best.y())) best = p;
        return best;
      };
      std::sort(places.begin(), places.end(), [&](const auto& x, const auto& y) {
        const Vec3 px = lowest(x), py = lowest(y);
        return std::tie(px.z(), px.x(), px.y()) < std::tie(py.z(), py.x(), py.y());
      });

      for (auto& place : places) {
        const Vec3 centre = std::accumulate(place.begin(), place.end(), Vec3(Vec3::Zero())) / static_cast<double>(place.size());
        found.push_back({i, j, std::move(place), centre, true});
      }
    }
  }

  // Joints of three or more parts: when sibling parts A and B and a third part C all touch at one
  // place, an A–B touch smaller than both A–C and B–C is two attached parts brushing each other at
  // their common support (star feet at the post, spokes at the hub, a frame's bars at a corner
  // leg): dropped.
  if (options.reduce_joints) {
    const double near = options.split_distance * tol;
    const auto touch_near = [&](std::size_t x, std::size_t y, const Vec3& at, std::size_t more_than) {
      for (const Place& q : found)
        if (((q.i == x && q.j == y) || (q.i == y && q.j == x)) && (q.centre - at).norm() <= near && q.points.size() > more_than)
          return true;
      return false;
    };
    // Siblings: meshes of about the same area and size (the members of a repeated structure).
    std::vector<double> area, size;
    for (const PartId p : graph.parts.ids()) {
      area.push_back(graph.parts[p].mesh->area());
      size.push_back((box[p.index()].max() - box[p.index()].min()).norm());
    }
    const auto siblings = [&](std::size_t x, std::size_t y) {
      return std::abs(area[x] - area[y]) <= 0.1 * std::max(area[x], area[y]) &&
             std::abs(size[x] - size[y]) <= 0.1 * std::max(size[x], size[y]);
    };
    for (Place& p : found)
      for (std::size_t k = 0; k < n && p.keep && siblings(p.i, p.j); ++k)
        if (k != p.i && k != p.j && touch_near(p.i, k, p.centre, p.points.size()) &&
            touch_near(p.j, k, p.centre, p.points.size()))
          p.keep = false;
  }

  std::vector<Contact> out;
  for (const Place& found_place : found) {
    if (!found_place.keep) continue;
    {
      const std::size_t i = found_place.i, j = found_place.j;
      const PartId a(i), b(j);
      const Part& pa = graph.parts[a];
      const Part& pb = graph.parts[b];
      {
        const std::vector<Vec3>& place = found_place.points;
        Contact c;
        c.name = pa.name + " : " + pb.name;
        c.a = a;
        c.b = b;
        const Vec3 centre = found_place.centre;
        bool line = false;
        Vec3 axis = Vec3::UnitX();
        double lo = 0.0, hi = 0.0;
        if (!pa.is_curve() && !pb.is_curve() && place.size() >= 3) {
          Mat3 cov = Mat3::Zero();
          for (const Vec3& p : place) cov += (p - centre) * (p - centre).transpose();
          const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
          axis = pca.eigenvectors().col(2);
          lo = std::numeric_limits<double>::infinity();
          hi = -lo;
          for (const Vec3& p : place) {
            lo = std::min(lo, (p - centre).dot(axis));
            hi = std::max(hi, (p - centre).dot(axis));
          }
          const double smaller = std::min(longest_extent(box[i]), longest_extent(box[j]));
          line = hi - lo >= options.line_fraction * smaller && options.line_points >= 2;
        }
        if (line) {
          c.kind = ContactKind::Line;
          for (std::size_t k = 0; k < options.line_points; ++k) {
            const double t = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(options.line_points - 1);
            const Vec3 p = centre + t * axis;
            c.coords_a.push_back(coord_on(pa, p));
            c.coords_b.push_back(coord_on(pb, p));
          }
        } else {
          c.kind = ContactKind::Point;
          c.coords_a.push_back(coord_on(pa, centre));
          c.coords_b.push_back(coord_on(pb, centre));
        }
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

}  // namespace topomorph
