// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph convert IN OUT` — between the TopoBlender XML and the native JSON graph.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cli/command.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct ConvertOptions {
  std::string input;
  std::string output;
};

int run_convert(const ConvertOptions& options, const GlobalOptions& global) {
  StructureGraph graph =
      storage::read_shape(options.input, {.load_meshes = false, .allow_outside_meshes = global.allow_outside_meshes});
  // Meshes stay where they are; their references are rewritten relative to the output's folder.
  const auto in_dir = std::filesystem::absolute(options.input).parent_path();
  const auto out_dir = std::filesystem::absolute(options.output).parent_path();
  std::size_t outside = 0;
  for (Part& part : graph.parts)
    if (!part.mesh_path.empty()) {
      part.mesh_path =
          (in_dir / part.mesh_path).lexically_normal().lexically_relative(out_dir.lexically_normal()).generic_string();
      if (!storage::mesh_reference_is_inside(part.mesh_path)) ++outside;
    }
  storage::write_shape(graph, options.output);
  if (outside > 0)
    spdlog::warn(
        "{}: {} mesh reference(s) now lead outside its folder (e.g. '{}'); reading it needs --allow-outside-meshes, "
        "or write OUT beside the meshes",
        options.output, outside, std::find_if(graph.parts.begin(), graph.parts.end(), [](const Part& p) {
                                   return !p.mesh_path.empty() && !storage::mesh_reference_is_inside(p.mesh_path);
                                 })->mesh_path);
  if (global.json)
    std::cout << nlohmann::json{{"input", options.input}, {"output", options.output}, {"parts", graph.part_count()}}.dump()
              << "\n";
  else
    std::cerr << "wrote " << options.output << " (" << graph.part_count() << " parts)\n";
  return 0;
}

}  // namespace

void add_convert_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a shape graph between formats (by extension: .xml, .json)");
  cmd->add_option("input", options->input, "Input shape file")->required();
  cmd->add_option("output", options->output, "Output shape file; mesh references are rewritten relative to it")->required();
  cmd->footer(examples({"topomorph convert chair.xml chair.json", "topomorph convert chair.json chair-copy.xml"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_convert(*options, global); }; });
}

}  // namespace topomorph::engine
