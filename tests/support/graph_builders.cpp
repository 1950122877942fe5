// SPDX-License-Identifier: GPL-3.0-or-later
#include "tests/support/graph_builders.h"

namespace topomorph::testing {

BSplineCurve line_curve(const Vec3& a, const Vec3& b, std::size_t controls) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < controls; ++i)
    pts.push_back(a + (b - a) * (static_cast<double>(i) / static_cast<double>(controls - 1)));
  return BSplineCurve(std::move(pts));
}

BSplineSheet flat_sheet(const Vec3& origin, const Vec3& du, const Vec3& dv, std::size_t n) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      pts.push_back(origin + du * (static_cast<double>(i) / static_cast<double>(n - 1)) +
                    dv * (static_cast<double>(j) / static_cast<double>(n - 1)));
  return BSplineSheet(n, n, std::move(pts));
}

PartId GraphBuilder::add_curve(const std::string& name, BSplineCurve curve) {
  return graph_.parts.push_back(
      Part{.name = name, .geometry = std::move(curve), .mesh_path = {}, .mesh = {}, .surface_samples = {}});
}

PartId GraphBuilder::add_sheet(const std::string& name, BSplineSheet sheet) {
  return graph_.parts.push_back(
      Part{.name = name, .geometry = std::move(sheet), .mesh_path = {}, .mesh = {}, .surface_samples = {}});
}

ContactId GraphBuilder::add_contact(const std::string& a, const std::string& b, PartCoord on_a, PartCoord on_b) {
  Contact c;
  c.name = a + " : " + b;
  c.a = graph_.part_id(a);
  c.b = graph_.part_id(b);
  c.coords_a = {on_a};
  c.coords_b = {on_b};
  return graph_.contacts.push_back(std::move(c));
}

GroupId GraphBuilder::add_group(const std::vector<std::string>& members) {
  std::vector<PartId> ids;
  for (const auto& m : members) ids.push_back(graph_.part_id(m));
  return graph_.groups.push_back(detect_symmetry(graph_, std::move(ids)));
}

StructureGraph simple_table() {
  GraphBuilder b("simple_table");
  b.add_sheet("top", flat_sheet({-0.6, -0.4, 0.75}, {1.2, 0, 0}, {0, 0.8, 0}));
  const char* names[4] = {"leg_a", "leg_b", "leg_c", "leg_d"};
  const Vec3 corners[4] = {{-0.55, -0.35, 0}, {0.55, -0.35, 0}, {0.55, 0.35, 0}, {-0.55, 0.35, 0}};
  for (int i = 0; i < 4; ++i) {
    b.add_curve(names[i], line_curve(corners[i], corners[i] + Vec3(0, 0, 0.75)));
    const double u = (corners[i].x() + 0.6) / 1.2, v = (corners[i].y() + 0.4) / 0.8;
    b.add_contact("top", names[i], {u, v}, {1.0, 0.0});
  }
  b.add_group({"leg_a", "leg_b", "leg_c", "leg_d"});
  return b.build();
}

StructureGraph simple_chair() {
  GraphBuilder b("simple_chair");
  b.add_sheet("seat", flat_sheet({-0.22, -0.22, 0.45}, {0.44, 0, 0}, {0, 0.44, 0}));
  b.add_sheet("back", flat_sheet({-0.2, 0.2, 0.6}, {0.4, 0, 0}, {0, 0.02, 0.35}));
  const char* legs[4] = {"leg_fl", "leg_fr", "leg_br", "leg_bl"};
  const Vec3 feet[4] = {{-0.2, -0.2, 0}, {0.2, -0.2, 0}, {0.2, 0.2, 0}, {-0.2, 0.2, 0}};
  for (int i = 0; i < 4; ++i) {
    b.add_curve(legs[i], line_curve(feet[i], feet[i] + Vec3(0, 0, 0.45)));
    b.add_contact("seat", legs[i], {(feet[i].x() + 0.22) / 0.44, (feet[i].y() + 0.22) / 0.44}, {1.0, 0.0});
  }
  b.add_curve("post_l", line_curve({-0.2, 0.2, 0.45}, {-0.2, 0.21, 0.8}));
  b.add_curve("post_r", line_curve({0.2, 0.2, 0.45}, {0.2, 0.21, 0.8}));
  b.add_contact("seat", "post_l", {0.045, 0.955}, {0.0, 0.0});
  b.add_contact("seat", "post_r", {0.955, 0.955}, {0.0, 0.0});
  b.add_contact("back", "post_l", {0.0, 0.5}, {0.7, 0.0});
  b.add_contact("back", "post_r", {1.0, 0.5}, {0.7, 0.0});
  b.add_group({"leg_fl", "leg_fr", "leg_br", "leg_bl"});
  b.add_group({"post_l", "post_r"});
  return b.build();
}

Correspondence chair_to_table_correspondence(const StructureGraph& chair, const StructureGraph& table) {
  const std::pair<const char*, const char*> pairs[] = {
      {"seat", "top"}, {"leg_fl", "leg_a"}, {"leg_fr", "leg_b"}, {"leg_br", "leg_c"}, {"leg_bl", "leg_d"}};
  Correspondence c;
  for (const auto& [s, t] : pairs) c.matches.push_back({{chair.part_id(s)}, {table.part_id(t)}});
  return c;
}

StructureGraph disconnected_graph() {
  GraphBuilder b("disconnected");
  b.add_curve("a", line_curve({0, 0, 0}, {0, 0, 1}));
  b.add_curve("b", line_curve({1, 0, 0}, {1, 0, 1}));
  return b.build();
}

StructureGraph single_part_graph() {
  GraphBuilder b("single");
  b.add_curve("only", line_curve({0, 0, 0}, {0, 0, 1}));
  return b.build();
}

}  // namespace topomorph::testing
