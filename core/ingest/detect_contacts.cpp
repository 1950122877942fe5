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
      // Linked within split_distance tolerances, or three sample spacings where samples are sparser
      // (a long seam sampled every few centimetres stays one place).
      const auto spacing = [&](std::size_t k) {
        return std::sqrt(graph.parts[PartId(k)].mesh->area() /
                         static_cast<double>(std::max<std::size_t>(samples[PartId(k)].size(), 1)));
      };
      const double link = std::max(options.split_distance * tol, 3.0 * std::max(spacing(i), spacing(j)));
      std::vector<std::vector<Vec3>> places = clusters_of(touching, link);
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

void drop_sibling_joints(StructureGraph& graph, double diagonal, const DetectContactsOptions& options) {
  const double near = options.split_distance * options.tolerance * diagonal;
  const auto where = [&](const Contact& c) -> Vec3 {
    const Vec3 pa = graph.parts[c.a].point(c.middle_a().u, c.middle_a().v);
    const Vec3 pb = graph.parts[c.b].point(c.middle_b().u, c.middle_b().v);
    return 0.5 * (pa + pb);
  };
  const auto at_end = [&](PartId p, const PartCoord& at) { return graph.parts[p].is_curve() && (at.u < 0.15 || at.u > 0.85); };
  std::vector<bool> drop(graph.contacts.size(), false);
  for (const ContactId id : graph.contacts.ids()) {
    const Contact& c = graph.contacts[id];
    const auto ga = graph.group_of(c.a), gb = graph.group_of(c.b);
    if (!ga || ga != gb || !at_end(c.a, c.middle_a()) || !at_end(c.b, c.middle_b())) continue;
    const Vec3 joint = where(c);
    const auto touches_near = [&](PartId x, PartId k) {
      for (const Contact& o : graph.contacts)
        if (o.touches(x) && o.other(x) == k && (where(o) - joint).norm() <= near) return true;
      return false;
    };
    for (const PartId k : graph.parts.ids())
      if (k != c.a && k != c.b && touches_near(c.a, k) && touches_near(c.b, k)) drop[id.index()] = true;
  }
  IdVector<ContactId, Contact> kept;
  for (const ContactId id : graph.contacts.ids())
    if (!drop[id.index()]) kept.push_back(graph.contacts[id]);
  graph.contacts = std::move(kept);
}

}  // namespace topomorph
