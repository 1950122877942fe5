// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph info FILE` — a shape's parts, contacts and symmetry groups.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/command.h"
#include "storage/shape_io.h"
#include "workers/ingest_task.h"

namespace topomorph::engine {
namespace {

struct InfoOptions {
  std::string file;
  bool no_meshes = false;
};

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json summary_json(const ShapeSummary& s) {
  nlohmann::json out;
  out["name"] = s.name;
  out["part_count"] = s.parts.size();
  out["curve_count"] = s.curve_count;
  out["sheet_count"] = s.sheet_count;
  out["contact_count"] = s.contacts.size();
  out["group_count"] = s.groups.size();
  out["component_count"] = s.component_count;
  out["height"] = s.height;
  out["bounding_box"] = {{"min", vec_json(s.bounding_box.min())}, {"max", vec_json(s.bounding_box.max())}};
  for (const PartSummary& p : s.parts) {
    nlohmann::json jp = {{"id", p.name}, {"kind", to_string(p.kind)}, {"controls", p.controls}, {"has_mesh", p.has_mesh}};
    jp[p.kind == PartKind::Curve ? "length" : "area"] = p.extent;
    if (p.has_mesh) jp["mesh"] = {{"vertices", p.mesh_vertices}, {"faces", p.mesh_faces}};
    out["parts"].push_back(jp);
  }
  out["contacts"] = nlohmann::json::array();
  for (const ContactSummary& c : s.contacts)
    out["contacts"].push_back({{"id", c.name},
                               {"parts", {c.part_a, c.part_b}},
                               {"kind", to_string(c.kind)},
                               {"gap", c.gap},
                               {"point", vec_json(0.5 * (c.point_a + c.point_b))}});
  out["groups"] = nlohmann::json::array();
  for (const GroupSummary& g : s.groups) {
    nlohmann::json jg = {{"members", g.members}, {"kind", to_string(g.kind)}};
    switch (g.kind) {
      case SymmetryKind::Reflection:
        jg["plane"] = {{"point", vec_json(g.generator.point)}, {"normal", vec_json(g.generator.normal)}};
        break;
      case SymmetryKind::Rotation:
        jg["axis"] = {
            {"point", vec_json(g.generator.point)}, {"direction", vec_json(g.generator.axis)}, {"order", g.generator.order}};
        break;
      case SymmetryKind::Translation:
        jg["translation"] = vec_json(g.generator.translation);
        break;
      case SymmetryKind::Unknown:
        break;
    }
    out["groups"].push_back(jg);
  }
  return out;
}

std::string generator_text(const GroupSummary& g) {
  const auto& gen = g.generator;
  switch (g.kind) {
    case SymmetryKind::Reflection:
      return fmt::format("plane n=({:.3f}, {:.3f}, {:.3f}) through ({:.3f}, {:.3f}, {:.3f})", gen.normal.x(), gen.normal.y(),
                         gen.normal.z(), gen.point.x(), gen.point.y(), gen.point.z());
    case SymmetryKind::Rotation:
      return fmt::format("axis ({:.3f}, {:.3f}, {:.3f}) through ({:.3f}, {:.3f}, {:.3f}), order {}", gen.axis.x(), gen.axis.y(),
                         gen.axis.z(), gen.point.x(), gen.point.y(), gen.point.z(), gen.order);
    case SymmetryKind::Translation:
      return fmt::format("step ({:.3f}, {:.3f}, {:.3f}) m", gen.translation.x(), gen.translation.y(), gen.translation.z());
    case SymmetryKind::Unknown:
      break;
  }
  return "-";
}

void print_table(const ShapeSummary& s) {
  std::cout << fmt::format(
      "shape {}: {} parts ({} curves, {} sheets), {} contacts, {} groups, {} component(s), height {:.4f} m\n\n", s.name,
      s.parts.size(), s.curve_count, s.sheet_count, s.contacts.size(), s.groups.size(), s.component_count, s.height);
  std::cout << fmt::format("{:<24} {:<6} {:>8} {:>14}  {}\n", "part", "kind", "controls", "length/area", "mesh");
  for (const PartSummary& p : s.parts)
    std::cout << fmt::format("{:<24} {:<6} {:>8} {:>12.4f} {}  {}\n", p.name, to_string(p.kind), p.controls, p.extent,
                             p.kind == PartKind::Curve ? "m " : "m²",
                             p.has_mesh ? fmt::format("{}v {}f", p.mesh_vertices, p.mesh_faces) : "-");
  std::cout << fmt::format("\n{:<36} {:<24} {:<24} {:<5} {:>9}\n", "contact", "part a", "part b", "kind", "gap (m)");
  for (const ContactSummary& c : s.contacts)
    std::cout << fmt::format("{:<36} {:<24} {:<24} {:<5} {:>9.5f}\n", c.name, c.part_a, c.part_b, to_string(c.kind), c.gap);
  std::cout << fmt::format("\n{:<6} {:<12} {}\n", "group", "type", "members / generator");
  for (std::size_t i = 0; i < s.groups.size(); ++i) {
    const GroupSummary& g = s.groups[i];
    std::string members;
    for (const auto& m : g.members) members += (members.empty() ? "" : " ") + m;
    std::cout << fmt::format("{:<6} {:<12} {}\n{:<6} {:<12} {}\n", i, to_string(g.kind), members, "", "", generator_text(g));
  }
}

int run_info(const InfoOptions& options, const GlobalOptions& global) {
  const StructureGraph graph =
      storage::read_shape(options.file, {.load_meshes = !options.no_meshes, .allow_outside_meshes = global.allow_outside_meshes});
  const workers::IngestRecord record = workers::run_ingest_task({TaskId(0), &graph});
  if (!record.ok) throw InvalidInput(options.file + ": " + (record.error.empty() ? record.issues.front().text() : record.error));
  if (global.json)
    std::cout << summary_json(record.summary).dump(2) << "\n";
  else
    print_table(record.summary);
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Summarize a shape graph: parts, contacts, symmetry groups");
  cmd->add_option("file", options->file, "Shape file (.xml TopoBlender graph or .json native graph)")->required();
  cmd->add_flag("--no-meshes", options->no_meshes, "Do not read the part meshes the file references");
  cmd->footer(examples({"topomorph info ../shared/data/topoblend-CB1_CB2/Source/SimpleChair1.xml",
                        "topomorph info --json shape.json | jq .groups"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_info(*options, global); }; });
}

}  // namespace topomorph::engine
