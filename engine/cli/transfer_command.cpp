// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph transfer SRC TGT --out FILE` — structure transfer (thesis §5.1.3): the
// source's parts and meshes deformed onto the target's structure; the graph in FILE, one OBJ per
// part in FILE's folder "<stem>.meshes/", referenced from the graph.
#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/blend/structure_transfer.h"
#include "core/common/errors.h"
#include "engine/cli/command.h"
#include "engine/cli/geotopo_flags.h"
#include "storage/obj_io.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct TransferOptions {
  std::string source;
  std::string target;
  std::string out;
  GeoTopoOptions geotopo{};
};

// "<index>_<name with anything but letters, digits, '-' and '_' replaced>.obj": unique per part.
std::string mesh_file_name(std::size_t index, const std::string& name) {
  std::string safe;
  for (const unsigned char c : name) safe += std::isalnum(c) != 0 || c == '-' || c == '_' ? static_cast<char>(c) : '_';
  return fmt::format("{:02}_{}.obj", index, safe);
}

int run_transfer(const TransferOptions& o, const GlobalOptions& global) {
  const StructureGraph source = storage::read_shape(o.source);
  const StructureGraph target = storage::read_shape(o.target);
  StructureTransferOptions options;
  options.geotopo = o.geotopo;
  StructureTransferResult r = transfer_structure(source, target, options);
  const std::filesystem::path out(o.out);
  const std::filesystem::path folder_name = out.stem().string() + ".meshes";
  const std::filesystem::path folder = out.parent_path() / folder_name;
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw CannotCreate("cannot create the mesh folder " + folder.string() + ": " + error.message());
  for (PartId q : r.graph.parts.ids()) {
    Part& part = r.graph.parts[q];
    const std::string file = mesh_file_name(q.index(), part.name);
    storage::write_obj(*part.mesh, folder / file);
    part.mesh_path = (folder_name / file).generic_string();
  }
  storage::write_shape(r.graph, out);
  if (global.json) {
    nlohmann::json parts = nlohmann::json::array();
    for (const TransferredPart& tp : r.parts)
      parts.push_back({{"part", r.graph.parts[tp.part].name},
                       {"source", source.parts[tp.source].name},
                       {"target", target.parts[tp.target].name},
                       {"mesh", r.graph.parts[tp.part].mesh_path}});
    nlohmann::json dropped = nlohmann::json::array();
    for (PartId d : r.dropped) dropped.push_back(source.parts[d].name);
    std::cout << nlohmann::json{{"output", o.out},
                                {"reversed", r.correspondence.reversed},
                                {"parts", parts},
                                {"dropped", dropped}}
                     .dump()
              << "\n";
  } else {
    std::cerr << fmt::format("wrote {} ({} parts, meshes in {}{})\n", o.out, r.graph.part_count(), folder.string(),
                             r.dropped.empty() ? "" : fmt::format("; {} source parts fitted nowhere", r.dropped.size()));
  }
  return 0;
}

}  // namespace

void add_transfer_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<TransferOptions>();
  CLI::App* cmd =
      app.add_subcommand("transfer", "Structure transfer: the source's parts and meshes deformed onto the target's structure");
  cmd->add_option("source", options->source, "Source shape file (its parts need meshes)")->required();
  cmd->add_option("target", options->target, "Target shape file (the structure)")->required();
  cmd->add_option("--out", options->out, "Output graph (.xml or .json); meshes go to <stem>.meshes/ beside it")
      ->required()
      ->check([](const std::string& s) {
        return storage::is_shape_file(s) ? std::string() : std::string("the output must end in .xml or .json");
      });
  add_geotopo_flags(cmd, options->geotopo);
  cmd->footer(examples({"topomorph transfer chair.xml stool.xml --out chair-as-stool.json"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_transfer(*options, global); }; });
}

}  // namespace topomorph::engine
