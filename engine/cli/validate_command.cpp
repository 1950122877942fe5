// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph validate FILE` — exit 0 valid, 1 invalid, 2 unreadable.
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/command.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct ValidateOptions {
  std::string file;
  bool no_meshes = false;
};

int report(const GlobalOptions& global, const std::string& file, const char* status, const std::vector<std::string>& problems,
           int code) {
  if (global.json) {
    std::cout << nlohmann::json{{"file", file}, {"status", status}, {"problems", problems}}.dump(2) << "\n";
  } else {
    std::cout << file << ": " << status << "\n";
    for (const auto& p : problems) std::cout << "  " << p << "\n";
  }
  return code;
}

int run_validate(const ValidateOptions& options, const GlobalOptions& global) {
  storage::ShapeReport shape;
  try {
    shape = storage::inspect_shape(options.file,
                                   {.load_meshes = !options.no_meshes, .allow_outside_meshes = global.allow_outside_meshes});
  } catch (const Error& e) {
    return report(global, options.file, "unreadable", {e.what()}, 2);
  }
  std::vector<std::string> problems;
  for (const auto& issue : shape.issues) problems.push_back(issue.text());
  if (!problems.empty()) return report(global, options.file, "invalid", problems, 1);
  return report(global, options.file, "valid", {}, 0);
}

}  // namespace

void add_validate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Check a shape graph; exit 0 valid, 1 invalid, 2 unreadable");
  cmd->add_option("file", options->file, "Shape file (.xml or .json)")->required();
  cmd->add_flag("--no-meshes", options->no_meshes, "Do not read (or require) the part meshes");
  cmd->footer(examples({"topomorph validate chair.xml && echo ok", "topomorph validate --json chair.json"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_validate(*options, global); }; });
}

}  // namespace topomorph::engine
