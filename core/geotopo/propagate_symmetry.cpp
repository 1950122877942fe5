// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: symmetry propagation.
#include "core/geotopo/propagate_symmetry.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/geotopo/deform_to_fit.h"
#include "core/geotopo/fit_geometry.h"

namespace topomorph {

void propagate_symmetry(const ShapeSamples& shape, SearchGroupId gid, PartId rep, DeformedShape& state,
                        std::vector<std::uint8_t>& skip, std::vector<Vec3>& buffer) {
  const SearchGroup& g = shape.groups()[gid];
  if (g.is_single() || g.kind == SymmetryKind::Unknown) return;
  const StructureGraph& graph = shape.graph();
  const std::size_t rep_index = static_cast<std::size_t>(std::find(g.members.begin(), g.members.end(), rep) - g.members.begin());
  if (rep_index >= g.members.size()) return;
  // An unmoved representative leaves its siblings as they are (they were generated from it before,
  // or are still the input): re-generating would only add rounding and defeat the rod cache.
  const bool rep_moved = state.is_moved(rep);
  const std::size_t nr = shape.control_count(rep);
  const auto rc = std::as_const(state).controls(static_cast<std::uint32_t>(rep.index()), nr);
  const Vec3 rep_centre = detail::polyline_centre(rc);
  const Part& rep_part = graph.parts[rep];
  for (std::size_t k = 0; k < g.members.size(); ++k) {
    const PartId m = g.members[k];
    if (m == rep || state.is_fixed(m) || skip[m.index()]) continue;
    if (!rep_moved) {
      skip[m.index()] = 1;
      continue;
    }
    const auto mi = static_cast<std::uint32_t>(m.index());
    const std::size_t nm = shape.control_count(m);
    const Vec3 m_centre = detail::polyline_centre(std::as_const(state).controls(mi, nm));
    buffer.assign(rc.begin(), rc.end());
    bool ok = true;
    switch (g.kind) {
      case SymmetryKind::Reflection: {
        const Vec3 n = g.generator.normal.normalized();
        double s = (m_centre - rep_centre).dot(n);
        if (std::abs(s) < 1e-9) {
          const Vec3 orig = detail::polyline_centre(graph.parts[m].controls()) - detail::polyline_centre(rep_part.controls());
          s = orig.dot(n);
        }
        const Vec3 plane = rep_centre + 0.5 * s * n;
        for (Vec3& x : buffer) x -= 2.0 * (x - plane).dot(n) * n;
        break;
      }
      case SymmetryKind::Rotation: {
        if (g.member_angle.size() != g.members.size()) {
          ok = false;
          break;
        }
        const Vec3 axis = g.generator.axis.normalized();
        const Vec3 orig_rep = rep_part.centre();
        const Vec3 centre = rep_centre + (g.axis_point - orig_rep);
        const double angle = g.member_angle[k] - g.member_angle[rep_index];
        const Mat3 r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
        for (Vec3& x : buffer) x = centre + r * (x - centre);
        break;
      }
      case SymmetryKind::Translation: {
        const Vec3 d = m_centre - rep_centre;
        for (Vec3& x : buffer) x += d;
        break;
      }
      case SymmetryKind::Unknown:
        ok = false;
        break;
    }
    if (!ok) continue;
    auto out = state.controls(mi, nm);
    const Part& mp = graph.parts[m];
    if (mp.is_curve() && rep_part.is_curve()) {
      detail::fit_curve(out, buffer);
    } else if (!mp.is_curve() && !rep_part.is_curve()) {
      detail::fit_sheet(out, mp.sheet().count_u(), mp.sheet().count_v(), buffer, rep_part.sheet().count_u(),
                        rep_part.sheet().count_v());
    } else {
      continue;  // mixed kinds in one group: leave the member to proximity
    }
    state.mark_moved(m);
    skip[m.index()] = 1;
  }
}

}  // namespace topomorph
