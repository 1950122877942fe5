// SPDX-License-Identifier: GPL-3.0-or-later
#include "tests/support/geotopo_pairs.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/synthetic/spline_shapes.h"

namespace topomorph::testing {
namespace {

constexpr double kPi = std::numbers::pi;

// Parts by name; contacts at the closest pair of sampled coordinates of the two parts.
class PairBuilder {
 public:
  explicit PairBuilder(std::string name) { graph_.name = std::move(name); }

  void curve(const std::string& name, BSplineCurve c) {
    graph_.parts.push_back(Part{.name = name, .geometry = std::move(c), .mesh_path = {}, .mesh = {}, .surface_samples = {}});
  }
  void sheet(const std::string& name, BSplineSheet s) {
    graph_.parts.push_back(Part{.name = name, .geometry = std::move(s), .mesh_path = {}, .mesh = {}, .surface_samples = {}});
  }
  // A point contact where the two parts come closest (sampled: 41 per curve, 21 × 21 per sheet).
  void touch(const std::string& a, const std::string& b) {
    const PartId ia = graph_.part_id(a), ib = graph_.part_id(b);
    const std::vector<PartCoord> ca = coords(graph_.parts[ia]), cb = coords(graph_.parts[ib]);
    double best = std::numeric_limits<double>::infinity();
    Contact c;
    c.name = a + " : " + b;
    c.a = ia;
    c.b = ib;
    c.coords_a = {ca[0]};
    c.coords_b = {cb[0]};
    for (const PartCoord& x : ca) {
      const Vec3 p = graph_.parts[ia].point(x.u, x.v);
      for (const PartCoord& y : cb)
        if (const double d = (p - graph_.parts[ib].point(y.u, y.v)).squaredNorm(); d < best) {
          best = d;
          c.coords_a = {x};
          c.coords_b = {y};
        }
    }
    graph_.contacts.push_back(std::move(c));
  }
  void group(const std::vector<std::string>& names) {
    std::vector<PartId> ids;
    for (const std::string& n : names) ids.push_back(graph_.part_id(n));
    graph_.groups.push_back(detect_symmetry(graph_, std::move(ids)));
  }
  [[nodiscard]] StructureGraph build() const { return graph_; }

 private:
  static std::vector<PartCoord> coords(const Part& part) {
    std::vector<PartCoord> out;
    const int n = part.is_curve() ? 41 : 21;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < (part.is_curve() ? 1 : n); ++j)
        out.push_back({i / double(n - 1), part.is_curve() ? 0.0 : j / double(n - 1)});
    return out;
  }
  StructureGraph graph_;
};

Vec3 flip_y(Vec3 p) {
  p.y() = -p.y();
  return p;
}

std::vector<Vec3> flip_y(const std::vector<Vec3>& points) {
  std::vector<Vec3> out;
  for (const Vec3& p : points) out.push_back(flip_y(p));
  return out;
}

// A left / right pair of sheets: `left` (at +y) and its mirror image in y = 0, grouped.
void sheet_pair(PairBuilder& b, const std::string& label, const BSplineSheet& left) {
  b.sheet(label + ".left", left);
  b.sheet(label + ".right", BSplineSheet(left.count_u(), left.count_v(), flip_y(left.controls())));
  b.group({label + ".left", label + ".right"});
}

// A circle of radius r in the x-z plane through `centre`, starting at the bottom (a closed loop).
BSplineCurve rim(const Vec3& centre, double r) {
  return curve_through(
      [&](double u) -> Vec3 {
        const double a = -kPi / 2 + 2 * kPi * u;
        return centre + r * Vec3(std::cos(a), 0, std::sin(a));
      },
      24);
}

}  // namespace

StructureGraph inset_leg_table(double front_inset, double back_inset) {
  PairBuilder b("inset_leg_table");
  b.sheet("top", topomorph::flat_sheet({-0.6, -0.4, 0.75}, {1.2, 0, 0}, {0, 0.8, 0}, 4, 4));
  const double yf = -0.4 + front_inset, yb = 0.4 - back_inset;
  const std::pair<const char*, Vec3> legs[4] = {{"leg.front.left", {-0.55, yf, 0}},
                                                {"leg.front.right", {0.55, yf, 0}},
                                                {"leg.back.right", {0.55, yb, 0}},
                                                {"leg.back.left", {-0.55, yb, 0}}};
  for (const auto& [name, foot] : legs) {
    b.curve(name, topomorph::line_curve(foot, foot + Vec3(0, 0, 0.75), 4));
    b.touch("top", name);
  }
  b.group({"leg.front.left", "leg.front.right", "leg.back.right", "leg.back.left"});
  return b.build();
}

StructureGraph constructed_airplane(AirplaneTail tail, double vee_degrees) {
  PairBuilder b("airplane");
  const double z = 1.0;
  b.curve("fuselage", topomorph::line_curve({-5, 0, z}, {5, 0, z}, 8));
  // Main wings: root on the axis, 5 m span, swept back.
  sheet_pair(b, "wing.main", quad_sheet({1.0, 0, z}, {-0.5, 5.0, z + 0.2}, {-1.0, 0, z}, {-1.5, 5.0, z + 0.2}, 4, 4));
  b.touch("fuselage", "wing.main.left");
  b.touch("fuselage", "wing.main.right");
  const double fin_root = -3.4, fin_chord = 1.4, fin_height = 1.8;
  // Root chord from (fin_root, ·) back by fin_chord; tip chord shorter and swept back.
  const auto upright_fin = [&] {
    return quad_sheet({fin_root, 0, z}, {fin_root - 0.9, 0, z + fin_height}, {fin_root - fin_chord, 0, z},
                      {fin_root - fin_chord - 0.3, 0, z + fin_height}, 4, 4);
  };
  switch (tail) {
    case AirplaneTail::Fin:
      b.sheet("tail.fin", upright_fin());
      b.touch("fuselage", "tail.fin");
      break;
    case AirplaneTail::VTail: {
      const double c = fin_height * std::cos(vee_degrees * kPi / 180), s = fin_height * std::sin(vee_degrees * kPi / 180);
      sheet_pair(b, "tail.fin",
                 quad_sheet({fin_root, 0, z}, {fin_root - 0.9, c, z + s}, {fin_root - fin_chord, 0, z},
                            {fin_root - fin_chord - 0.3, c, z + s}, 4, 4));
      b.touch("fuselage", "tail.fin.left");
      b.touch("fuselage", "tail.fin.right");
      break;
    }
    case AirplaneTail::FinAndStabilizers:
    case AirplaneTail::TTail: {
      b.sheet("tail.fin", upright_fin());
      b.touch("fuselage", "tail.fin");
      const bool high = tail == AirplaneTail::TTail;
      const double sz = high ? z + fin_height : z, sx = high ? fin_root - 0.9 : fin_root - 0.1;
      sheet_pair(b, "tail.stabilizer",
                 quad_sheet({sx, 0, sz}, {sx - 0.5, 1.8, sz}, {sx - 1.0, 0, sz}, {sx - 1.2, 1.8, sz}, 4, 4));
      const char* holder = high ? "tail.fin" : "fuselage";
      b.touch(holder, "tail.stabilizer.left");
      b.touch(holder, "tail.stabilizer.right");
      break;
    }
  }
  return b.build();
}

namespace {

// constructed_velocipede with the saddle `seat_rise` above the cranks and, when stem_rise > 0, the
// handlebar on a stem ("handlebar.stem") that rises that much above the head tube.
StructureGraph velocipede(bool tricycle, double seat_rise, double stem_rise, const std::string& name) {
  PairBuilder b(name);
  const double rf = tricycle ? 0.26 : 0.33, rr = tricycle ? 0.18 : 0.33;
  const double xf = tricycle ? 0.4 : 0.5, xr = tricycle ? -0.38 : -0.5;
  const Vec3 front(xf, 0, rf), rear(xr, 0, rr);
  b.curve("wheel.front.rim", rim(front, rf));
  b.curve("wheel.front.hub", topomorph::line_curve(front - Vec3(0, 0.05, 0), front + Vec3(0, 0.05, 0), 4));
  b.touch("wheel.front.rim", "wheel.front.hub");
  // Fork blades from the head tube's foot down to the hub's ends, a head tube above.
  const Vec3 head_foot = front + Vec3(-0.12, 0, rf + 0.08), head_top = head_foot + Vec3(-0.04, 0, 0.15);
  b.curve("frame.tube.head", topomorph::line_curve(head_foot, head_top, 4));
  const BSplineCurve blade = polyline_curve({head_foot, head_foot + Vec3(0.02, 0.05, -0.08), front + Vec3(0, 0.05, 0)}, 5);
  b.curve("fork.left", blade);
  b.curve("fork.right", BSplineCurve(flip_y(blade.controls())));
  for (const char* f : {"fork.left", "fork.right"}) {
    b.touch("frame.tube.head", f);
    b.touch("wheel.front.hub", f);
  }
  b.group({"fork.left", "fork.right"});
  const Vec3 bar_centre = head_top + Vec3(0.05, 0, 0.05 + stem_rise);
  b.curve("handlebar.bar", topomorph::line_curve(bar_centre + Vec3(0, -0.25, 0), bar_centre + Vec3(0, 0.25, 0), 5));
  if (stem_rise > 0.0) {
    b.curve("handlebar.stem", topomorph::line_curve(head_top, bar_centre, 4));
    b.touch("frame.tube.head", "handlebar.stem");
    b.touch("handlebar.stem", "handlebar.bar");
  } else {
    b.touch("frame.tube.head", "handlebar.bar");
  }
  // Rear.
  const Vec3 foot(0.1 * xr, 0, tricycle ? rr + 0.1 : rr - 0.05);  // where seat tube and cranks meet
  if (!tricycle) {
    b.curve("wheel.rear.rim", rim(rear, rr));
    b.curve("wheel.rear.hub", topomorph::line_curve(rear - Vec3(0, 0.065, 0), rear + Vec3(0, 0.065, 0), 4));
    b.touch("wheel.rear.rim", "wheel.rear.hub");
    const BSplineCurve chain = polyline_curve({foot, foot + Vec3(-0.08, 0.035, 0), rear + Vec3(0, 0.065, 0)}, 5);
    b.curve("frame.stay.chain.left", chain);
    b.curve("frame.stay.chain.right", BSplineCurve(flip_y(chain.controls())));
    b.group({"frame.stay.chain.left", "frame.stay.chain.right"});
    b.curve("frame.tube.main", topomorph::line_curve(head_foot + Vec3(0, 0, 0.05), foot, 5));
    b.touch("frame.tube.head", "frame.tube.main");
    for (const char* s : {"frame.stay.chain.left", "frame.stay.chain.right"}) {
      b.touch("frame.tube.main", s);
      b.touch("wheel.rear.hub", s);
    }
  } else {
    const double track = 0.36;
    for (const char* side : {"left", "right"}) {
      const double y = std::string(side) == "left" ? track / 2 : -track / 2;
      const std::string w = std::string("wheel.rear.") + side;
      b.curve(w + ".rim", rim(rear + Vec3(0, y, 0), rr));
      b.curve(w + ".hub", topomorph::line_curve(rear + Vec3(0, y - 0.04, 0), rear + Vec3(0, y + 0.04, 0), 4));
      b.touch(w + ".rim", w + ".hub");
    }
    b.group({"wheel.rear.left.rim", "wheel.rear.right.rim"});
    b.group({"wheel.rear.left.hub", "wheel.rear.right.hub"});
    b.curve("frame.axle", topomorph::line_curve(rear + Vec3(0, -track / 2, 0), rear + Vec3(0, track / 2, 0), 4));
    b.touch("wheel.rear.left.hub", "frame.axle");
    b.touch("wheel.rear.right.hub", "frame.axle");
    b.curve("frame.tube.main", polyline_curve({head_foot + Vec3(0, 0, 0.05), foot, rear}, 6));
    b.touch("frame.tube.head", "frame.tube.main");
    b.touch("frame.axle", "frame.tube.main");
  }
  // Seat tube and saddle; cranks and pedals at the seat tube's foot.
  const Vec3 seat_top = foot + Vec3(-0.15, 0, seat_rise);
  b.curve("frame.tube.seat", topomorph::line_curve(foot, seat_top, 4));
  b.touch("frame.tube.main", "frame.tube.seat");
  b.sheet("seat.saddle", topomorph::flat_sheet(seat_top + Vec3(-0.1, -0.07, 0), {0.26, 0, 0}, {0, 0.14, 0}, 4, 3));
  b.touch("seat.saddle", "frame.tube.seat");
  for (const char* side : {"left", "right"}) {
    const double s = std::string(side) == "left" ? 1.0 : -1.0;
    const Vec3 end = foot + Vec3(0.12 * s, s * 0.08, -0.12 * s);
    b.curve(std::string("crank.") + side, polyline_curve({foot, foot + Vec3(0, s * 0.07, 0), end}, 4));
    b.sheet(std::string("pedal.") + side,
            topomorph::flat_sheet(end + Vec3(-0.05, s > 0 ? 0 : -0.07, 0), {0.1, 0, 0}, {0, 0.07, 0}, 3, 3));
    b.touch("frame.tube.seat", std::string("crank.") + side);
    b.touch(std::string("pedal.") + side, std::string("crank.") + side);
  }
  return b.build();
}

}  // namespace

StructureGraph constructed_velocipede(bool tricycle) {
  return velocipede(tricycle, tricycle ? 0.35 : 0.55, 0.0, tricycle ? "tricycle" : "bicycle");
}

StructureGraph tall_end_bicycle(bool tall_handlebar) {
  return tall_handlebar ? velocipede(false, 0.3, 0.5, "bicycle-tall-handlebar")
                        : velocipede(false, 1.1, 0.0, "bicycle-tall-saddle");
}

}  // namespace topomorph::testing
