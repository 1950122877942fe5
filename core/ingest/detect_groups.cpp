// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: symmetry groups from part geometry.
#include "core/ingest/detect_groups.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <set>

#include "core/common/errors.h"
#include "core/geometry/cgal/mesh_proximity.h"
#include "core/geometry/frames.h"

namespace topomorph {
namespace {

struct PartFacts {
  Vec3 centre = Vec3::Zero();   // centroid of the samples
  Vec3 extents = Vec3::Zero();  // principal extents, largest first
  double area = 0.0;
  std::vector<Vec3> few;  // evenly strided subset for matching
};

PartFacts facts_of(const Part& part, const std::vector<Vec3>& samples, std::size_t few) {
  PartFacts f;
  f.centre = std::accumulate(samples.begin(), samples.end(), Vec3(Vec3::Zero())) / static_cast<double>(samples.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : samples) cov += (p - f.centre) * (p - f.centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : samples) {
    const Vec3 q = pca.eigenvectors().transpose() * (p - f.centre);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  f.extents = Vec3(hi[2] - lo[2], hi[1] - lo[1], hi[0] - lo[0]);
  f.area = part.mesh ? part.mesh->area() : 0.0;
  const std::size_t stride = std::max<std::size_t>(1, samples.size() / std::max<std::size_t>(few, 1));
  for (std::size_t k = 0; k < samples.size(); k += stride) f.few.push_back(samples[k]);
  return f;
}

class Matcher {
 public:
  Matcher(const StructureGraph& graph, const IdVector<PartId, std::vector<Vec3>>& samples, double diagonal,
          const DetectGroupsOptions& o)
      : graph_(graph), o_(o), tol_(o.match_tolerance * diagonal) {
    for (PartId p : graph.parts.ids()) {
      facts_.push_back(facts_of(graph.parts[p], samples[p], o.match_samples));
      TOPOMORPH_CHECK(graph.parts[p].mesh.has_value(), "detect_groups: part '" + graph.parts[p].name + "' has no mesh");
      surface_.emplace_back(*graph.parts[p].mesh);
    }
  }

  [[nodiscard]] const PartFacts& facts(PartId p) const { return facts_[p.index()]; }
  [[nodiscard]] double tolerance() const { return tol_; }

  [[nodiscard]] bool congruent(PartId a, PartId b) const {
    const Part &pa = graph_.parts[a], &pb = graph_.parts[b];
    if (pa.kind() != pb.kind()) return false;
    const PartFacts &fa = facts(a), &fb = facts(b);
    for (int k = 0; k < 3; ++k)
      if (std::abs(fa.extents[k] - fb.extents[k]) > o_.size_tolerance * std::max(fa.extents[k], fb.extents[k]) + tol_)
        return false;
    return std::abs(fa.area - fb.area) <= o_.size_tolerance * std::max(fa.area, fb.area);
  }

  // Mean distance, both ways, between part a moved by `map` and part b: samples of each to the other's
  // surface (not to its samples, which lie centimetres apart on a large panel).
  [[nodiscard]] double mismatch(PartId a, PartId b, const Affine3& map) const {
    const Affine3 back = map.inverse();
    double sum = 0.0;
    for (const Vec3& p : facts(a).few) sum += surface_[b.index()].closest(map * p).distance;
    for (const Vec3& p : facts(b).few) sum += surface_[a.index()].closest(back * p).distance;
    return sum / static_cast<double>(facts(a).few.size() + facts(b).few.size());
  }

 private:
  const StructureGraph& graph_;
  DetectGroupsOptions o_;
  double tol_;
  std::vector<PartFacts> facts_;
  std::vector<MeshProximity> surface_;
};

Affine3 reflection(const Vec3& point, const Vec3& normal) {
  Affine3 m = Affine3::Identity();
  m.linear() = Mat3::Identity() - 2.0 * normal * normal.transpose();
  m.translation() = 2.0 * point.dot(normal) * normal;
  return m;
}

Affine3 rotation_about(const Vec3& point, const Vec3& axis, double angle) {
  Affine3 m = Affine3::Identity();
  m.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  m.translation() = point - m.linear() * point;
  return m;
}

Affine3 translation_by(const Vec3& step) {
  Affine3 m = Affine3::Identity();
  m.translation() = step;
  return m;
}

// Members ordered around the axis when they form a rotation group, else empty.
std::vector<PartId> as_rotation(const Matcher& m, const std::vector<PartId>& set, const DetectGroupsOptions& o) {
  const std::size_t n = set.size();
  Vec3 o_c = Vec3::Zero();
  for (PartId p : set) o_c += m.facts(p).centre;
  o_c /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (PartId p : set) cov += (m.facts(p).centre - o_c) * (m.facts(p).centre - o_c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  if (!(pca.eigenvalues()[1] > 0.25 * pca.eigenvalues()[2])) return {};  // centres not spread on a circle
  Vec3 axis = pca.eigenvectors().col(0);
  if (axis.z() < 0) axis = -axis;
  const Vec3 x = any_perpendicular(axis), y = axis.cross(x);
  std::vector<std::pair<double, PartId>> angle;
  double mean_r = 0.0;
  std::vector<double> radius;
  for (PartId p : set) {
    const Vec3 d = m.facts(p).centre - o_c;
    if (std::abs(d.dot(axis)) > m.tolerance()) return {};
    const Vec3 flat = d - d.dot(axis) * axis;
    radius.push_back(flat.norm());
    mean_r += flat.norm();
    angle.emplace_back(std::atan2(flat.dot(y), flat.dot(x)), p);
  }
  mean_r /= static_cast<double>(n);
  if (!(mean_r > m.tolerance())) return {};
  for (double r : radius)
    if (std::abs(r - mean_r) > o.spacing_tolerance * mean_r + m.tolerance()) return {};
  std::sort(angle.begin(), angle.end());
  const double step = 2.0 * std::numbers::pi / static_cast<double>(n);
  const double slack = o.angle_tolerance_deg * std::numbers::pi / 180.0;
  for (std::size_t k = 0; k < n; ++k) {
    double gap = angle[(k + 1) % n].first - angle[k].first;
    if (k + 1 == n) gap += 2.0 * std::numbers::pi;
    if (std::abs(gap - step) > slack) return {};
  }
  const Affine3 turn = rotation_about(o_c, axis, step);
  for (std::size_t k = 0; k < n; ++k)
    if (m.mismatch(angle[k].second, angle[(k + 1) % n].second, turn) > m.tolerance()) return {};
  std::vector<PartId> out;
  for (const auto& [a, p] : angle) out.push_back(p);
  return out;
}

// Members ordered along the line when they form a translation group, else empty.
std::vector<PartId> as_translation(const Matcher& m, const std::vector<PartId>& set, const DetectGroupsOptions& o) {
  const std::size_t n = set.size();
  Vec3 c = Vec3::Zero();
  for (PartId p : set) c += m.facts(p).centre;
  c /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (PartId p : set) cov += (m.facts(p).centre - c) * (m.facts(p).centre - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  const Vec3 line = pca.eigenvectors().col(2);
  std::vector<std::pair<double, PartId>> along;
  for (PartId p : set) {
    const Vec3 d = m.facts(p).centre - c;
    if ((d - d.dot(line) * line).norm() > m.tolerance()) return {};
    along.emplace_back(d.dot(line), p);
  }
  std::sort(along.begin(), along.end());
  const double mean_step = (along.back().first - along.front().first) / static_cast<double>(n - 1);
  if (!(mean_step > m.tolerance())) return {};
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (std::abs(along[k + 1].first - along[k].first - mean_step) > o.spacing_tolerance * mean_step + m.tolerance()) return {};
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const PartId p = along[k].second, q = along[k + 1].second;
    if (m.mismatch(p, q, translation_by(m.facts(q).centre - m.facts(p).centre)) > m.tolerance()) return {};
  }
  std::vector<PartId> out;
  for (const auto& [t, p] : along) out.push_back(p);
  return out;
}

}  // namespace

std::vector<SymmetryGroup> detect_groups(const StructureGraph& graph, const IdVector<PartId, std::vector<Vec3>>& samples,
                                         double diagonal, const DetectGroupsOptions& options) {
  TOPOMORPH_CHECK(samples.size() == graph.part_count(), "detect_groups: one sample set per part is needed");
  TOPOMORPH_CHECK(diagonal > 0.0, "detect_groups: the shape's diagonal must be positive");
  for (PartId p : graph.parts.ids())
    TOPOMORPH_CHECK(!samples[p].empty(), "detect_groups: part '" + graph.parts[p].name + "' has no samples");
  const Matcher m(graph, samples, diagonal, options);
  const std::size_t n = graph.part_count();

  // Congruence classes (transitive closure of the pairwise test), each in id order.
  std::vector<std::size_t> cls(n);
  std::iota(cls.begin(), cls.end(), 0);
  const auto root = [&](std::size_t i) {
    while (cls[i] != i) i = cls[i] = cls[cls[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (m.congruent(PartId(i), PartId(j))) {
        const std::size_t a = root(i), b = root(j);
        if (a != b) cls[std::max(a, b)] = std::min(a, b);
      }
  std::map<std::size_t, std::vector<PartId>> classes;
  for (std::size_t i = 0; i < n; ++i) classes[root(i)].push_back(PartId(i));

  std::vector<bool> used(n, false);
  std::vector<std::vector<PartId>> member_sets;
  const auto take = [&](const std::vector<PartId>& members) {
    for (PartId p : members) used[p.index()] = true;
    member_sets.push_back(members);
  };
  const auto free_of = [&](const std::vector<PartId>& set) {
    std::vector<PartId> out;
    for (PartId p : set)
      if (!used[p.index()]) out.push_back(p);
    return out;
  };

  // Mirror candidates: every congruent pair that a plane maps onto each other; the plane most of
  // them share is the shape's own mirror plane.
  struct Pair {
    PartId a, b;
    Vec3 point, normal;
    double error = 0.0;
    std::size_t support = 0;
  };
  std::vector<Pair> pairs;
  for (const auto& [key, members] : classes) {
    const std::vector<PartId> set = free_of(members);
    for (std::size_t x = 0; x < set.size(); ++x)
      for (std::size_t y = x + 1; y < set.size(); ++y) {
        const Vec3 ca = m.facts(set[x]).centre, cb = m.facts(set[y]).centre;
        const Vec3 d = ca - cb;
        if (!(d.norm() > m.tolerance())) continue;  // coincident centres: no plane between them
        const Vec3 normal = d.normalized(), point = 0.5 * (ca + cb);
        const double error = m.mismatch(set[x], set[y], reflection(point, normal));
        if (error <= m.tolerance()) pairs.push_back({set[x], set[y], point, normal, error, 0});
      }
  }
  for (Pair& p : pairs)
    for (const Pair& q : pairs)
      if (std::abs(p.normal.dot(q.normal)) > std::cos(options.angle_tolerance_deg * std::numbers::pi / 180.0) &&
          std::abs((p.point - q.point).dot(p.normal)) <= m.tolerance())
        ++p.support;
  // Most shared plane first; on a tie (a table or a bed symmetric both ways), the plane across x,
  // the left-right axis of the authors' data and of the benchmark; then the better match.
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    if (x.support != y.support) return x.support > y.support;
    if (std::abs(std::abs(x.normal.x()) - std::abs(y.normal.x())) > 0.5) return std::abs(x.normal.x()) > std::abs(y.normal.x());
    return x.error < y.error;
  });
  const Pair* global = nullptr;
  for (const Pair& p : pairs)
    if (p.support >= 2 && (global == nullptr || p.support > global->support)) global = &p;
  const auto symmetric_under = [&](const Pair& plane, const std::vector<PartId>& set) {
    const Affine3 mirror = reflection(plane.point, plane.normal);
    for (PartId p : set) {
      const Vec3 image = mirror * m.facts(p).centre;
      if (std::none_of(set.begin(), set.end(), [&](PartId q) { return (m.facts(q).centre - image).norm() <= m.tolerance(); }))
        return false;
    }
    return true;
  };

  // Repeated structures: a whole class first, then the members of a class that touch one part. A
  // row (translation) counts only when the shape's mirror plane maps it onto itself (bars across
  // a chair's back); rows beside the plane (a six-legged bed's legs) pair up across it instead.
  for (const auto& [key, members] : classes) {
    if (members.size() < 3) continue;
    std::vector<std::vector<PartId>> candidates{members};
    for (PartId hub : graph.parts.ids()) {
      const std::vector<PartId> touching = graph.neighbours(hub);
      std::vector<PartId> around;
      for (PartId p : members)
        if (std::find(touching.begin(), touching.end(), p) != touching.end()) around.push_back(p);
      if (around.size() >= 3 && around.size() < members.size()) candidates.push_back(around);
    }
    for (const auto& candidate : candidates) {
      const std::vector<PartId> set = free_of(candidate);
      if (set.size() < 3 || set.size() != candidate.size()) continue;
      if (auto r = as_rotation(m, set, options); !r.empty())
        take(r);
      else if (auto t = as_translation(m, set, options); !t.empty() && (!global || symmetric_under(*global, t)))
        take(t);
    }
  }

  // The shape's mirror plane as the pairs left free by repeated structures see it: parts a rotation
  // group explains (a bicycle's spokes, front and rear) do not vote.
  const auto same_plane = [&](const Pair& p, const Pair& q) {
    return std::abs(p.normal.dot(q.normal)) > std::cos(options.angle_tolerance_deg * std::numbers::pi / 180.0) &&
           std::abs((p.point - q.point).dot(p.normal)) <= m.tolerance();
  };
  const Pair* mirror_plane = nullptr;
  std::size_t mirror_support = 1;
  for (const Pair& p : pairs) {
    if (used[p.a.index()] || used[p.b.index()]) continue;
    const auto support = static_cast<std::size_t>(std::count_if(
        pairs.begin(), pairs.end(), [&](const Pair& q) { return !used[q.a.index()] && !used[q.b.index()] && same_plane(p, q); }));
    if (support > mirror_support) {  // pairs are in preference order: the first of the most supported
      mirror_support = support;
      mirror_plane = &p;
    }
  }
  // Two parts that each mirror onto themselves across a plane parallel to the pair's, through their
  // own centres, and that span along its normal at least half their separation (two equal wheels
  // one behind the other) are a translated copy as much as a mirrored one: off the shape's mirror
  // plane they are not a symmetry of the shape. Bars and panels thin across the plane (a chair's
  // front and back stretchers) stay pairs.
  const auto wide_self_mirrored = [&](PartId x, const Pair& p) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& q : m.facts(x).few) {
      lo = std::min(lo, q.dot(p.normal));
      hi = std::max(hi, q.dot(p.normal));
    }
    const double separation = (m.facts(p.a).centre - m.facts(p.b).centre).norm();
    return hi - lo >= 0.5 * separation && m.mismatch(x, x, reflection(m.facts(x).centre, p.normal)) <= m.tolerance();
  };
  // A mirror match no other pair shares (a stem and a seat post that happen to mirror each other)
  // is a coincidence, not a symmetry of the shape — unless no plane is shared at all.
  const std::size_t shared = pairs.empty() ? 1 : std::min<std::size_t>(2, pairs.front().support);
  for (const Pair& p : pairs) {
    if (p.support < shared || used[p.a.index()] || used[p.b.index()]) continue;
    if (options.drop_translated_pairs && mirror_plane != nullptr && !same_plane(p, *mirror_plane) && wide_self_mirrored(p.a, p) &&
        wide_self_mirrored(p.b, p))
      continue;
    take({p.a, p.b});
  }

  std::sort(member_sets.begin(), member_sets.end(), [](const auto& x, const auto& y) {
    return *std::min_element(x.begin(), x.end()) < *std::min_element(y.begin(), y.end());
  });
  std::vector<SymmetryGroup> out;
  for (auto& members : member_sets) out.push_back(detect_symmetry(graph, members));
  return out;
}

}  // namespace topomorph
