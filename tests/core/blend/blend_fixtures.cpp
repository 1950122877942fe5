// SPDX-License-Identifier: GPL-3.0-or-later
#include "tests/core/blend/blend_fixtures.h"

#include <algorithm>
#include <limits>

#include "tests/support/graph_builders.h"

namespace topomorph::testing {
namespace {

// The parameter of a straight post's point at height z (clamped cubic parameters are not arc
// length, so contacts are placed by projection, as the generators snap them).
double u_at(const Vec3& bottom, const Vec3& top, const Vec3& p) { return line_curve(bottom, top).closest_parameter(p); }

PartCoord uv_at(const BSplineSheet& sheet, const Vec3& p) {
  const Vec2 uv = sheet.closest_parameter(p);
  return {uv.x(), uv.y()};
}

}  // namespace

PartMatch named_match(const StructureGraph& source, const StructureGraph& target, const std::vector<std::string>& s,
                      const std::vector<std::string>& t, SplitForm split, std::vector<std::uint16_t> pieces) {
  PartMatch m;
  for (const auto& n : s) m.source.push_back(source.part_id(n));
  for (const auto& n : t) m.target.push_back(target.part_id(n));
  m.origin = MatchOrigin::Given;
  m.split = split;
  m.pieces = std::move(pieces);
  return m;
}

Correspondence match_by_name(const StructureGraph& source, const StructureGraph& target) {
  Correspondence c;
  for (const Part& p : source.parts)
    if (target.find_part(p.name)) c.matches.push_back(named_match(source, target, {p.name}, {p.name}));
  return c;
}

StructureGraph fixture_table(const std::string& name, bool stretcher, double leg_height, double top_width) {
  GraphBuilder b(name);
  const double hw = top_width / 2.0, hd = 0.4;
  const BSplineSheet top = flat_sheet({-hw, -hd, leg_height}, {top_width, 0, 0}, {0, 2 * hd, 0});
  b.add_sheet("top", top);
  const char* legs[4] = {"leg_a", "leg_b", "leg_c", "leg_d"};
  const double x = hw - 0.05, y = hd - 0.05;
  const Vec3 feet[4] = {{-x, -y, 0}, {x, -y, 0}, {x, y, 0}, {-x, y, 0}};
  for (int i = 0; i < 4; ++i) {
    b.add_curve(legs[i], line_curve(feet[i], feet[i] + Vec3(0, 0, leg_height)));
    b.add_contact("top", legs[i], uv_at(top, feet[i] + Vec3(0, 0, leg_height)), {1.0, 0.0});
  }
  if (stretcher) {
    const double z = 0.5 * leg_height;
    b.add_curve("stretcher", line_curve({-x, -y, z}, {x, -y, z}));
    b.add_contact("leg_a", "stretcher", {0.5, 0.0}, {0.0, 0.0});
    b.add_contact("leg_b", "stretcher", {0.5, 0.0}, {1.0, 0.0});
  }
  b.add_group({"leg_a", "leg_b", "leg_c", "leg_d"});
  return b.build();
}

BlendPair grow_pair() {
  BlendPair p{fixture_table("plain_table", false), fixture_table("stretcher_table", true, 0.7, 1.1), {}};
  p.correspondence = match_by_name(p.source, p.target);
  return p;
}

BlendPair shrink_pair() {
  BlendPair p{fixture_table("stretcher_table", true, 0.7, 1.1), fixture_table("plain_table", false), {}};
  p.correspondence = match_by_name(p.source, p.target);
  return p;
}

StructureGraph fixture_back(const std::string& name, int bars, bool rail) {
  GraphBuilder b(name);
  const BSplineSheet seat = flat_sheet({-0.25, -0.25, 0.45}, {0.5, 0, 0}, {0, 0.5, 0});
  b.add_sheet("seat", seat);
  b.add_curve("post_l", line_curve({-0.2, 0.2, 0.45}, {-0.2, 0.2, 0.95}));
  b.add_curve("post_r", line_curve({0.2, 0.2, 0.45}, {0.2, 0.2, 0.95}));
  b.add_contact("seat", "post_l", uv_at(seat, {-0.2, 0.2, 0.45}), {0.0, 0.0});
  b.add_contact("seat", "post_r", uv_at(seat, {0.2, 0.2, 0.45}), {0.0, 0.0});
  if (bars == 0) {
    b.add_sheet("panel", flat_sheet({-0.2, 0.2, 0.55}, {0.4, 0, 0}, {0, 0, 0.35}));
    const double u = u_at({-0.2, 0.2, 0.45}, {-0.2, 0.2, 0.95}, {-0.2, 0.2, 0.725});
    b.add_contact("panel", "post_l", {0.0, 0.5}, {u, 0.0});
    b.add_contact("panel", "post_r", {1.0, 0.5}, {u, 0.0});
  } else {
    std::vector<std::string> names;
    for (int k = 0; k < bars; ++k) {
      const double z = 0.6 + 0.25 * k / std::max(1, bars - 1);
      const std::string bar = "bar_" + std::to_string(k);
      b.add_curve(bar, line_curve({-0.2, 0.2, z}, {0.2, 0.2, z}));
      const double u = u_at({-0.2, 0.2, 0.45}, {-0.2, 0.2, 0.95}, {-0.2, 0.2, z});
      b.add_contact("post_l", bar, {u, 0.0}, {0.0, 0.0});
      b.add_contact("post_r", bar, {u, 0.0}, {1.0, 0.0});
      names.push_back(bar);
    }
    if (bars > 1) b.add_group(names);
  }
  if (rail) {
    b.add_curve("rail", line_curve({-0.2, 0.2, 0.95}, {0.2, 0.2, 0.95}));
    b.add_contact("post_l", "rail", {1.0, 0.0}, {0.0, 0.0});
    b.add_contact("post_r", "rail", {1.0, 0.0}, {1.0, 0.0});
  }
  b.add_group({"post_l", "post_r"});
  return b.build();
}

BlendPair split_clone_pair() {
  BlendPair p{fixture_back("panel_back", 0), fixture_back("bar_back", 3), {}};
  p.correspondence = match_by_name(p.source, p.target);
  p.correspondence.matches.push_back(named_match(p.source, p.target, {"panel"}, {"bar_0", "bar_1", "bar_2"}));
  return p;
}

StructureGraph fixture_cut_source() {
  GraphBuilder b("long_bar");
  b.add_curve("post_l", line_curve({-0.4, 0, 0}, {-0.4, 0, 1}));
  b.add_curve("post_r", line_curve({0.4, 0, 0}, {0.4, 0, 1}));
  b.add_curve("bar", line_curve({-0.4, 0, 0.5}, {0.4, 0, 0.5}, 9));
  const double u = u_at({0, 0, 0}, {0, 0, 1}, {0, 0, 0.5});
  b.add_contact("post_l", "bar", {u, 0.0}, {0.0, 0.0});
  b.add_contact("post_r", "bar", {u, 0.0}, {1.0, 0.0});
  b.add_group({"post_l", "post_r"});
  return b.build();
}

StructureGraph fixture_cut_target() {
  GraphBuilder b("two_bars");
  b.add_curve("post_l", line_curve({-0.4, 0, 0}, {-0.4, 0, 1}));
  b.add_curve("post_r", line_curve({0.4, 0, 0}, {0.4, 0, 1}));
  b.add_curve("post_m", line_curve({0, 0, 0}, {0, 0, 1}));
  b.add_curve("bar_l", line_curve({-0.4, 0, 0.6}, {0, 0, 0.6}));
  b.add_curve("bar_r", line_curve({0, 0, 0.6}, {0.4, 0, 0.6}));
  const double u = u_at({0, 0, 0}, {0, 0, 1}, {0, 0, 0.6});
  b.add_contact("post_l", "bar_l", {u, 0.0}, {0.0, 0.0});
  b.add_contact("post_m", "bar_l", {u, 0.0}, {1.0, 0.0});
  b.add_contact("post_m", "bar_r", {u, 0.0}, {0.0, 0.0});
  b.add_contact("post_r", "bar_r", {u, 0.0}, {1.0, 0.0});
  b.add_group({"post_l", "post_r"});
  return b.build();
}

BlendPair split_cut_pair() {
  BlendPair p{fixture_cut_source(), fixture_cut_target(), {}};
  p.correspondence = match_by_name(p.source, p.target);
  // target[k] received piece pieces[k]: bar_r is the second half (u in [0.5, 1]) of the source bar.
  p.correspondence.matches.push_back(named_match(p.source, p.target, {"bar"}, {"bar_r", "bar_l"}, SplitForm::Cut, {1, 0}));
  return p;
}

BlendPair merge_pair() {
  GraphBuilder s("two_stretchers");
  s.add_curve("post_l", line_curve({-0.4, 0, 0}, {-0.4, 0, 1}));
  s.add_curve("post_r", line_curve({0.4, 0, 0}, {0.4, 0, 1}));
  s.add_curve("low", line_curve({-0.4, 0, 0.3}, {0.4, 0, 0.3}));
  s.add_curve("high", line_curve({-0.4, 0, 0.7}, {0.4, 0, 0.7}));
  const double u3 = u_at({0, 0, 0}, {0, 0, 1}, {0, 0, 0.3}), u7 = u_at({0, 0, 0}, {0, 0, 1}, {0, 0, 0.7});
  const double u5 = u_at({0, 0, 0}, {0, 0, 1}, {0, 0, 0.5});
  s.add_contact("post_l", "low", {u3, 0.0}, {0.0, 0.0});
  s.add_contact("post_r", "low", {u3, 0.0}, {1.0, 0.0});
  s.add_contact("post_l", "high", {u7, 0.0}, {0.0, 0.0});
  s.add_contact("post_r", "high", {u7, 0.0}, {1.0, 0.0});
  s.add_group({"post_l", "post_r"});
  GraphBuilder t("one_stretcher");
  t.add_curve("post_l", line_curve({-0.4, 0, 0}, {-0.4, 0, 1}));
  t.add_curve("post_r", line_curve({0.4, 0, 0}, {0.4, 0, 1}));
  t.add_curve("middle", line_curve({-0.4, 0, 0.5}, {0.4, 0, 0.5}));
  t.add_contact("post_l", "middle", {u5, 0.0}, {0.0, 0.0});
  t.add_contact("post_r", "middle", {u5, 0.0}, {1.0, 0.0});
  t.add_group({"post_l", "post_r"});
  BlendPair p{s.build(), t.build(), {}};
  p.correspondence = match_by_name(p.source, p.target);
  p.correspondence.matches.push_back(named_match(p.source, p.target, {"low", "high"}, {"middle"}));
  return p;
}

BlendPair rail_pair() {
  BlendPair p{fixture_back("open_back", 1), fixture_back("railed_back", 1, true), {}};
  p.correspondence = match_by_name(p.source, p.target);
  return p;
}

double part_distance(const Part& a, const Part& b) {
  const auto samples = [](const Part& p) { return p.sample(p.is_curve() ? 33 : 9); };
  const std::vector<Vec3> sa = samples(a), sb = samples(b);
  const auto directed = [](const std::vector<Vec3>& x, const std::vector<Vec3>& y) {
    double worst = 0.0;
    for (const Vec3& p : x) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& q : y) best = std::min(best, (p - q).norm());
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::max(directed(sa, sb), directed(sb, sa));
}

double worst_part_distance(const StructureGraph& blended, const StructureGraph& reference,
                           const std::vector<PartId>& counterpart) {
  if (blended.part_count() != reference.part_count() || counterpart.size() != blended.part_count())
    return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t i = 0; i < blended.part_count(); ++i)
    worst = std::max(worst, part_distance(blended.parts[PartId(i)], reference.parts[counterpart[i]]));
  return worst;
}

}  // namespace topomorph::testing
