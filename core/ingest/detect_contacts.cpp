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

const char* to_string(PlaceVerdict verdict) {
  switch (verdict) {
    case PlaceVerdict::Contact:
      return "contact";
    case PlaceVerdict::Hidden:
      return "hidden";
    case PlaceVerdict::Implied:
      return "implied";
    case PlaceVerdict::Excess:
      return "excess";
  }
  return "?";
}

DetectContactsResult detect_contacts(const StructureGraph& graph, const IdVector<PartId, std::vector<Vec3>>& samples,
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
  // Linked within split_distance tolerances, or three sample spacings where samples are sparser
  // (a long seam sampled every few centimetres stays one place).
  const auto spacing = [&](std::size_t k) {
    return std::sqrt(graph.parts[PartId(k)].mesh->area() /
                     static_cast<double>(std::max<std::size_t>(samples[PartId(k)].size(), 1)));
  };
  const auto link_of = [&](std::size_t i, std::size_t j) {
    return std::max(options.split_distance * tol, 3.0 * std::max(spacing(i), spacing(j)));
  };

  struct Found {
    ContactPlace evidence;
    std::vector<Vec3> points;
  };
  std::vector<Found> found;
  const std::size_t n = graph.part_count();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Box3 grown_i(box[i].min() - Vec3::Constant(tol), box[i].max() + Vec3::Constant(tol));
      if (!grown_i.intersects(box[j])) continue;
      const PartId a(i), b(j);
      // Samples of each part touching the other: within the tolerance of its surface, or inside it.
      struct Touch {
        Vec3 p;
        double distance;  // to the other mesh; 0 inside it
        double depth;     // to the other mesh when inside it, else 0
      };
      std::vector<Touch> touching;
      for (int side = 0; side < 2; ++side) {
        const PartId from = side == 0 ? a : b;
        const std::size_t other = side == 0 ? j : i;
        for (const Vec3& s : samples[from]) {
          if (!near_box(box[other], s, tol)) continue;
          const double d = proximity[other].closest(s).distance;
          const bool in = proximity[other].contains(s);
          if (d <= tol || in) touching.push_back({s, in ? 0.0 : d, in ? d : 0.0});
        }
      }
      if (touching.empty()) continue;
      std::vector<Vec3> points;
      for (const Touch& t : touching) points.push_back(t.p);
      std::vector<std::vector<Vec3>> places = clusters_of(points, link_of(i, j));
      // The largest places win; then a stable order by each place's lowest point.
      std::stable_sort(places.begin(), places.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
      const auto lowest = [](const std::vector<Vec3>& place) {
        Vec3 best = place.front();
        for (const Vec3& p : place)
          if (std::tie(p.z(), p.x(), p.y()) < std::tie(best.z(), best.x(), best.y())) best = p;
        return best;
      };
      const double smaller = std::min(longest_extent(box[i]), longest_extent(box[j]));
      std::vector<Found> pair_places;
      for (auto& place : places) {
        Found f;
        f.evidence.a = a;
        f.evidence.b = b;
        f.evidence.samples = place.size();
        f.evidence.smaller = smaller;
        f.evidence.centre = std::accumulate(place.begin(), place.end(), Vec3(Vec3::Zero())) / static_cast<double>(place.size());
        f.evidence.gap = std::numeric_limits<double>::infinity();
        for (const Vec3& p : place) {
          const auto t = std::find_if(touching.begin(), touching.end(), [&](const Touch& x) { return x.p == p; });
          f.evidence.inside += t->distance == 0.0 ? 1 : 0;
          f.evidence.gap = std::min(f.evidence.gap, t->distance);
          f.evidence.depth = std::max(f.evidence.depth, t->depth);
        }
        f.evidence.extent = 0.0;
        if (place.size() >= 2) {
          Mat3 cov = Mat3::Zero();
          for (const Vec3& p : place) cov += (p - f.evidence.centre) * (p - f.evidence.centre).transpose();
          const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
          const Vec3 axis = pca.eigenvectors().col(2);
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (const Vec3& p : place) {
            lo = std::min(lo, (p - f.evidence.centre).dot(axis));
            hi = std::max(hi, (p - f.evidence.centre).dot(axis));
          }
          f.evidence.extent = hi - lo;
        }
        if (options.drop_hidden && n > 2) {
          for (std::size_t k = 0; k < n && f.evidence.verdict == PlaceVerdict::Contact; ++k) {
            if (k == i || k == j) continue;
            const bool all_inside = std::all_of(
                place.begin(), place.end(), [&](const Vec3& p) { return near_box(box[k], p, 0.0) && proximity[k].contains(p); });
            if (all_inside) f.evidence.verdict = PlaceVerdict::Hidden;
          }
        }
        f.points = std::move(place);
        pair_places.push_back(std::move(f));
      }
      std::size_t kept = 0;
      for (Found& f : pair_places)
        if (f.evidence.verdict == PlaceVerdict::Contact && ++kept > options.max_contacts_per_pair)
          f.evidence.verdict = PlaceVerdict::Excess;
      std::stable_sort(pair_places.begin(), pair_places.end(), [&](const Found& x, const Found& y) {
        const Vec3 px = lowest(x.points), py = lowest(y.points);
        return std::tie(px.z(), px.x(), px.y()) < std::tie(py.z(), py.x(), py.y());
      });
      for (Found& f : pair_places) found.push_back(std::move(f));
    }
  }

  // Thickness of each part: twice the median distance of its samples to its abstraction.
  // At most 64 evenly strided samples each, and only for parts in a touching place.
  std::vector<double> thickness(n, -1.0);
  const auto thickness_of = [&](std::size_t k) {
    if (thickness[k] >= 0.0) return thickness[k];
    const Part& part = graph.parts[PartId(k)];
    const std::vector<Vec3>& all = samples[PartId(k)];
    std::vector<double> d;
    const std::size_t stride = std::max<std::size_t>(1, all.size() / 64);
    for (std::size_t s = 0; s < all.size(); s += stride) {
      const PartCoord c = coord_on(part, all[s]);
      d.push_back((all[s] - part.point(c.u, c.v)).norm());
    }
    thickness[k] = 0.0;
    if (!d.empty()) {
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
      thickness[k] = 2.0 * d[d.size() / 2];
    }
    return thickness[k];
  };
  // A third part touching both at this place: a kept place of each with it within the link
  // distance of this place's centre.
  const auto touches_near = [&](std::size_t x, std::size_t k, const Vec3& at, double link) {
    const PartId lo(std::min(x, k)), hi(std::max(x, k));
    for (const Found& f : found)
      if (f.evidence.a == lo && f.evidence.b == hi && f.evidence.verdict == PlaceVerdict::Contact)
        for (const Vec3& p : f.points)
          if ((p - at).norm() <= link) return true;
    return false;
  };
  // How deep a point lies in a part: its distance to the part's abstraction over half the part's
  // thickness (≤ 1: within the tube or plate around the axis or mid-surface).
  const auto reach_of = [&](std::size_t k, const Vec3& p) {
    const Part& part = graph.parts[PartId(k)];
    const PartCoord c = coord_on(part, p);
    const double half = 0.5 * thickness_of(k);
    return half > 0.0 ? (p - part.point(c.u, c.v)).norm() / half : std::numeric_limits<double>::infinity();
  };
  for (Found& f : found) {
    const std::size_t i = f.evidence.a.index(), j = f.evidence.b.index();
    if (f.evidence.verdict != PlaceVerdict::Contact) continue;
    f.evidence.thickness_a = thickness_of(i);
    f.evidence.thickness_b = thickness_of(j);
    f.evidence.reach_a = reach_of(i, f.evidence.centre);
    f.evidence.reach_b = reach_of(j, f.evidence.centre);
    const double link = link_of(i, j);
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i || k == j || !touches_near(i, k, f.evidence.centre, link) || !touches_near(j, k, f.evidence.centre, link))
        continue;
      const double r = reach_of(k, f.evidence.centre);
      if (!f.evidence.via || r < f.evidence.reach_via) {
        f.evidence.via = PartId(k);
        f.evidence.reach_via = r;
      }
    }
    if (f.evidence.via) f.evidence.thickness_via = thickness_of(f.evidence.via->index());
  }
  // Decided on the places as found (not in sequence), so the order of parts does not matter.
  for (Found& f : found) {
    ContactPlace& e = f.evidence;
    if (e.verdict != PlaceVerdict::Contact) continue;
    const bool curves = graph.parts[e.a].is_curve() && graph.parts[e.b].is_curve();
    if (options.drop_implied && curves && e.via && e.reach_via <= 1.0 && e.depth <= options.near_miss_depth * tol)
      e.verdict = PlaceVerdict::Implied;
  }

  DetectContactsResult result;
  for (Found& f : found) {
    result.places.push_back(f.evidence);
    if (f.evidence.verdict != PlaceVerdict::Contact) continue;
    const std::size_t i = f.evidence.a.index(), j = f.evidence.b.index();
    const PartId a(i), b(j);
    const Part& pa = graph.parts[a];
    const Part& pb = graph.parts[b];
    const std::vector<Vec3>& place = f.points;
    Contact c;
    c.name = pa.name + " : " + pb.name;
    c.a = a;
    c.b = b;
    const Vec3 centre = f.evidence.centre;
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
      line = hi - lo >= options.line_fraction * f.evidence.smaller && options.line_points >= 2;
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
    result.contacts.push_back(std::move(c));
  }
  return result;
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
    // The common support is a part outside the group: three members meeting only each other at
    // one point (a tripod's legs at its apex) are joined to each other, not through a sibling.
    for (const PartId k : graph.parts.ids())
      if (k != c.a && k != c.b && graph.group_of(k) != ga && touches_near(c.a, k) && touches_near(c.b, k))
        drop[id.index()] = true;
  }
  IdVector<ContactId, Contact> kept;
  for (const ContactId id : graph.contacts.ids())
    if (!drop[id.index()]) kept.push_back(graph.contacts[id]);
  graph.contacts = std::move(kept);
}

}  // namespace topomorph
