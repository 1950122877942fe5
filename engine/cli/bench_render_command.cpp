// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench render` — the time to draw and encode one shape picture (draw list,
// then PNG bytes), on a shape file or the first generated shape with the asked part count.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/render/pictures.h"
#include "core/synthetic/collection.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "storage/cairo_canvas.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct BenchRenderOptions {
  std::string shape;  ///< empty = generated
  std::size_t parts = 20;
  std::vector<int> size{512, 512};
  std::size_t repeat = 20;
  std::string format = "png";
};

/// The first shape of the default collection seed (categories in canonical order, index 0, 1, ...)
/// with exactly `parts` parts. \throw NotFound when none of the first 200 per category has.
StructureGraph generated_shape_with(std::size_t parts) {
  const CollectionSpec spec;
  for (std::size_t index = 0; index < 200; ++index)
    for (const Category c : kAllCategories) {
      GeneratedShape g = generate_shape(c, spec.shape, shape_seed(spec.seed, c, index));
      if (g.graph.part_count() == parts) {
        g.graph.name = shape_name(c, index);
        return g.graph;
      }
    }
  throw NotFound(fmt::format("bench render: no generated shape with {} parts among the first 200 per category", parts));
}

/// CPU seconds this process has used: on a shared machine, steadier than wall time.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

int run(const BenchRenderOptions& o, const GlobalOptions& global) {
  const StructureGraph graph = o.shape.empty() ? generated_shape_with(o.parts)
                                               : storage::read_shape(o.shape, {.load_meshes = true, .require_meshes = false});
  const storage::ImageFormat format = o.format == "svg"   ? storage::ImageFormat::Svg
                                      : o.format == "pdf" ? storage::ImageFormat::Pdf
                                                          : storage::ImageFormat::Png;
  const ShapePictureOptions options{.width = o.size[0], .height = o.size[1]};
  std::vector<double> draw_ms;
  std::vector<double> total_ms;
  std::vector<double> cpu_ms;
  std::size_t bytes = 0;
  std::size_t items = 0;
  for (std::size_t k = 0; k < o.repeat; ++k) {
    const double cpu_start = cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    const DrawList list = shape_picture(graph, options);
    const auto drawn = std::chrono::steady_clock::now();
    bytes = storage::paint(list, format).size();
    const auto end = std::chrono::steady_clock::now();
    cpu_ms.push_back(1e3 * (cpu_seconds() - cpu_start));
    items = list.items.size();
    draw_ms.push_back(std::chrono::duration<double, std::milli>(drawn - start).count());
    total_ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
  }
  if (global.json) {
    std::cout << nlohmann::ordered_json{{"shape", graph.name},
                                        {"parts", graph.part_count()},
                                        {"width", o.size[0]},
                                        {"height", o.size[1]},
                                        {"format", o.format},
                                        {"repeat", o.repeat},
                                        {"items", items},
                                        {"bytes", bytes},
                                        {"draw_list_ms_median", percentile(draw_ms, 0.5)},
                                        {"total_ms_median", percentile(total_ms, 0.5)},
                                        {"total_ms_p90", percentile(total_ms, 0.9)},
                                        {"cpu_ms_median", percentile(cpu_ms, 0.5)}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << fmt::format(
        "bench render: {} ({} parts) at {} × {} px, {} × {}: {} draw items, {} bytes\n"
        "  draw list  median {:.2f} ms\n  draw + {}  median {:.2f} ms, p90 {:.2f} ms (wall); median {:.2f} ms CPU\n",
        graph.name, graph.part_count(), o.size[0], o.size[1], o.repeat, o.format, items, bytes, percentile(draw_ms, 0.5),
        o.format, percentile(total_ms, 0.5), percentile(total_ms, 0.9), percentile(cpu_ms, 0.5));
  }
  return kExitOk;
}

}  // namespace

void add_bench_render_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchRenderOptions>();
  CLI::App* cmd = bench.add_subcommand("render", "Time to draw one shape picture and encode it (one thread)");
  cmd->add_option("shape", o->shape, "Shape file; default: the first generated shape with --parts parts");
  cmd->add_option("--parts", o->parts, "Part count of the generated shape")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--size", o->size, "Picture size W H in pixels")
      ->expected(2)
      ->check(CLI::Range(64, 16384))
      ->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "Timed repetitions")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--format", o->format, "png, svg or pdf")->check(CLI::IsMember({"png", "svg", "pdf"}))->capture_default_str();
  cmd->footer(examples({"topomorph bench render", "topomorph --json bench render --parts 20 --size 512 512 --repeat 50"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run(*o, global); }; });
}

}  // namespace topomorph::engine
