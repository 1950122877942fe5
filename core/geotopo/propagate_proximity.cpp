// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: proximity propagation.
#include "core/geotopo/propagate_proximity.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "core/geotopo/propagate_symmetry.h"

namespace topomorph {
namespace {

void translate(std::span<Vec3> controls, const Vec3& d) {
  for (Vec3& x : controls) x += d;
}

// x ↦ t1 + s·R·(x − p1) with R the minimal rotation of (p2 − p1) onto (t2 − t1) and s the length
// ratio (clamped): the code's two-handle deformation reduced to its similarity part.
void two_handles(std::span<Vec3> controls, const Vec3& p1, const Vec3& p2, const Vec3& t1, const Vec3& t2) {
  const Vec3 v = p2 - p1, w = t2 - t1;
  if (v.norm() < 1e-9 || w.norm() < 1e-9) {
    translate(controls, 0.5 * ((t1 - p1) + (t2 - p2)));
    return;
  }
  const double s = std::clamp(w.norm() / v.norm(), 0.05, 20.0);
  Mat3 r = Eigen::Quaterniond::FromTwoVectors(v, w).toRotationMatrix();
  if (!r.allFinite()) r = Mat3::Identity();
  const Mat3 m = s * r;
  for (Vec3& x : controls) x = t1 + m * (x - p1);
}

void least_squares_similarity(std::span<Vec3> controls, const std::vector<PropagationScratch::Constraint>& cs) {
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(cs.size())), dst(3, static_cast<Eigen::Index>(cs.size()));
  for (std::size_t k = 0; k < cs.size(); ++k) {
    src.col(static_cast<Eigen::Index>(k)) = cs[k].now;
    dst.col(static_cast<Eigen::Index>(k)) = cs[k].wanted;
  }
  Eigen::Matrix4d t = Eigen::umeyama(src, dst, true);
  const double scale = std::cbrt(std::abs(t.topLeftCorner<3, 3>().determinant()));
  if (!t.allFinite() || !(scale > 0.05 && scale < 20.0)) {
    Vec3 mean = Vec3::Zero();
    for (const auto& c : cs) mean += c.wanted - c.now;
    translate(controls, mean / static_cast<double>(cs.size()));
    return;
  }
  const Mat3 a = t.topLeftCorner<3, 3>();
  const Vec3 b = t.topRightCorner<3, 1>();
  for (Vec3& x : controls) x = a * x + b;
}

}  // namespace

void propagate_proximity(const ShapeSamples& shape, DeformedShape& state, PropagationScratch& sc, bool use_symmetry) {
  const std::size_t n = shape.part_count();
  sc.level.assign(n, -1);
  sc.placed.assign(n, 0);
  sc.frontier.clear();
  for (PartId p : shape.graph().parts.ids())
    if (state.is_fixed(p)) {
      sc.level[p.index()] = 0;
      sc.placed[p.index()] = 1;
      sc.frontier.push_back(p);
    }
  const auto& contacts = shape.contacts();
  for (std::int32_t level = 1; !sc.frontier.empty(); ++level) {
    sc.next.clear();
    for (PartId f : sc.frontier)
      for (PartId q : shape.neighbours(f))
        if (!sc.placed[q.index()]) sc.next.push_back(q);
    std::sort(sc.next.begin(), sc.next.end());
    sc.next.erase(std::unique(sc.next.begin(), sc.next.end()), sc.next.end());
    sc.frontier.clear();
    for (PartId p : sc.next) {
      if (sc.placed[p.index()]) continue;  // placed by symmetry earlier in this level
      const auto pi = static_cast<std::uint32_t>(p.index());
      const std::size_t nc = shape.control_count(p);
      auto controls = state.controls(pi, nc);
      const std::size_t cv = shape.count_v(p);
      sc.constraints.clear();
      for (ContactId c : shape.contacts_of(p)) {
        const ContactRods& r = contacts[c];
        const bool on_a = r.a == p;
        const PartId q = on_a ? r.b : r.a;
        if (sc.level[q.index()] < 0 || sc.level[q.index()] >= level) continue;
        const auto qc = std::as_const(state).controls(static_cast<std::uint32_t>(q.index()), shape.control_count(q));
        const Vec3 q_point = apply_basis(on_a ? r.mid_b : r.mid_a, qc, shape.count_v(q));
        const Vec3 p_point = apply_basis(on_a ? r.mid_a : r.mid_b, std::span<const Vec3>(controls.data(), nc), cv);
        sc.constraints.push_back({p_point, q_point + (on_a ? r.offset : Vec3(-r.offset)), on_a ? r.coord_a : r.coord_b});
      }
      if (!sc.constraints.empty()) {
        const auto& cs = sc.constraints;
        const bool is_curve = cv == 1;
        std::size_t bi = 0, bj = 0;
        double far = -1.0;
        for (std::size_t i = 0; i < cs.size(); ++i)
          for (std::size_t j = i + 1; j < cs.size(); ++j) {
            const double du = cs[i].at.u - cs[j].at.u, dv = is_curve ? 0.0 : cs[i].at.v - cs[j].at.v;
            const double d = std::sqrt(du * du + dv * dv);
            if (d > far) {
              far = d;
              bi = i;
              bj = j;
            }
          }
        bool satisfied = true;
        for (const auto& c : cs) satisfied = satisfied && (c.wanted - c.now).squaredNorm() < 1e-24;
        if (satisfied) {
          // Already where its placed neighbours want it: leave it untouched, so its rods stay cached.
        } else if (cs.size() == 1 || far < 0.2) {
          Vec3 mean = Vec3::Zero();
          for (const auto& c : cs) mean += c.wanted - c.now;
          mean /= static_cast<double>(cs.size());
          translate(controls, mean);
          state.mark_moved(p);
        } else if (is_curve || cs.size() == 2) {
          two_handles(controls, cs[bi].now, cs[bj].now, cs[bi].wanted, cs[bj].wanted);
          state.mark_moved(p);
        } else {
          least_squares_similarity(controls, cs);
          state.mark_moved(p);
        }
      }
      sc.placed[p.index()] = 1;
      sc.level[p.index()] = level;
      sc.frontier.push_back(p);
      if (use_symmetry) {
        const SearchGroupId g = shape.group_of(p);
        propagate_symmetry(shape, g, p, state, sc.placed, sc.buffer);
        for (PartId m : shape.groups()[g].members)
          if (m != p && sc.placed[m.index()] && sc.level[m.index()] < 0) {
            sc.level[m.index()] = level;
            sc.frontier.push_back(m);
          }
      }
    }
  }
}

}  // namespace topomorph
