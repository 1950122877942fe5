// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph render` — pictures (PNG, SVG or PDF by the output's extension) of a shape,
// of a correspondence between two shapes, and of a store's distance matrix.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/collection/distance_matrix.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "core/render/pictures.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/geotopo_flags.h"
#include "engine/cli/picture_sources.h"
#include "scheduler/local_executor.h"
#include "scheduler/progress.h"
#include "storage/analysis_store.h"
#include "storage/cairo_canvas.h"
#include "storage/correspondence_json.h"
#include "storage/native_graph.h"
#include "storage/shape_io.h"
#include "storage/store_reader.h"

namespace topomorph::engine {
namespace {

struct RenderOptions {
  std::string out;
  std::string view = "iso";
  std::vector<int> size;  ///< W H, empty = the layout's default
  bool labels = false;
};

struct ShapeRenderOptions {
  RenderOptions common;
  std::string shape;
};

struct CorrespondenceRenderOptions {
  RenderOptions common;
  std::vector<std::string> shapes;  ///< SRC TGT
  std::string from;                 ///< a correspondence JSON; empty = run GeoTopo
  GeoTopoOptions geotopo;
};

struct ThumbnailRenderOptions {
  RenderOptions common;  ///< common.out is the folder
  std::string store;
  std::size_t threads = 0;
  bool quiet = false;
};

struct HeatmapRenderOptions {
  RenderOptions common;
  std::string store;
};

struct BlendRenderOptions {
  RenderOptions common;           ///< common.size is the cell size
  std::string dir;                ///< a blend run folder or a store with blend runs
  std::vector<std::string> pair;  ///< A B
  std::int64_t path = -1;         ///< -1 = the best-ranked path
  bool distinct = false;
  std::string run;  ///< a store's run name, RESULTS/blends/<run>
  std::size_t columns = 10;
};

struct MapRenderOptions {
  RenderOptions common;
  std::string store;
};

/// Meshes are drawn when present; a shape whose meshes are missing is drawn from its curves and sheets.
storage::ReadShapeOptions picture_read_options() { return {.load_meshes = true, .require_meshes = false}; }

ShapeDrawingOptions drawing_options(const RenderOptions& o) {
  return {.view = parse_view(o.view).value_or(View::Iso), .has_labels = o.labels};
}

void set_size(const RenderOptions& o, int& width, int& height) {
  if (o.size.size() == 2) {
    width = o.size[0];
    height = o.size[1];
  }
}

void report_written(const GlobalOptions& global, const std::string& what, const std::string& out, const DrawList& list) {
  if (global.json)
    std::cout << nlohmann::ordered_json{{"picture", what}, {"out", out}, {"width", list.width}, {"height", list.height}}.dump(2)
              << "\n";
  else
    std::cout << fmt::format("wrote {} ({} × {} px): {}\n", out, list.width, list.height, what);
}

int run_shape(const ShapeRenderOptions& o, const GlobalOptions& global) {
  const StructureGraph graph = storage::read_shape(o.shape, picture_read_options());
  ShapePictureOptions options{.drawing = drawing_options(o.common)};
  set_size(o.common, options.width, options.height);
  const DrawList list = shape_picture(graph, options);
  storage::write_picture(list, o.common.out);
  report_written(global, fmt::format("{} ({} parts, {} view)", graph.name, graph.part_count(), o.common.view), o.common.out,
                 list);
  return kExitOk;
}

/// The document's pairs as one match per pair; the picture joins shared parts into split / merge
/// matches (join_shared_parts), so split members share one colour.
Correspondence correspondence_of(const std::vector<PartPair>& pairs) {
  Correspondence c;
  for (const auto& [s, t] : pairs) c.matches.push_back(PartMatch{.source = {s}, .target = {t}, .origin = MatchOrigin::Given});
  return c;
}

std::string extra_member(const storage::CorrespondenceDocument& d, const std::string& name) {
  for (const auto& [key, value] : d.extra)
    if (key == name) {
      const auto j = nlohmann::json::parse(value);
      return j.is_string() ? j.get<std::string>() : j.dump();
    }
  return {};
}

int run_correspondence(const CorrespondenceRenderOptions& o, const GlobalOptions& global) {
  const StructureGraph source = storage::read_shape(o.shapes[0], picture_read_options());
  const StructureGraph target = storage::read_shape(o.shapes[1], picture_read_options());
  Correspondence correspondence;
  std::vector<std::string> caption;
  if (!o.from.empty()) {
    const auto document = storage::read_correspondence_json(o.from);
    if (document.error) throw InvalidInput(o.from + ": the method failed on this pair: " + *document.error);
    correspondence = correspondence_of(storage::resolve_pairs(document, source, target, o.from));
    const std::string direction = extra_member(document, "direction");
    caption.push_back(fmt::format("{} correspondence from {}: energy {:.4f}{}", document.method, o.from, document.energy,
                                  direction.empty() ? "" : ", direction " + direction));
  } else {
    const GeoTopoResult r = correspond(source, target, o.geotopo);
    correspondence = r.correspondence;
    caption.push_back(fmt::format("GeoTopo energy {:.4f} (Ed {:.4f}, Ec {:.4f}, Es {:.4f}); forward {:.4f}, backward {:.4f}",
                                  r.energy, r.terms.deformation, r.terms.connectivity, r.terms.split, r.energy_forward,
                                  r.energy_backward));
    caption.push_back(fmt::format("direction {} ({} searched onto {}){}", r.reversed ? "backward" : "forward",
                                  r.reversed ? target.name : source.name, r.reversed ? source.name : target.name,
                                  r.turned ? ", target turned 180°" : ""));
  }
  CorrespondencePictureOptions options{.drawing = drawing_options(o.common), .caption = caption};
  set_size(o.common, options.width, options.height);
  const DrawList list = correspondence_picture(source, target, correspondence, options);
  storage::write_picture(list, o.common.out);

  const auto names = [](const StructureGraph& g, const std::vector<PartId>& ids) {
    std::vector<std::string> out;
    for (const PartId p : ids) out.push_back(g.parts[p].name);
    return out;
  };
  const auto lost_source = names(source, unmatched_source(correspondence, source));
  const auto lost_target = names(target, unmatched_target(correspondence, target));
  if (global.json) {
    std::cout << nlohmann::ordered_json{{"picture", "correspondence"},
                                        {"out", o.common.out},
                                        {"source", source.name},
                                        {"target", target.name},
                                        {"matches", join_shared_parts(correspondence).matches.size()},
                                        {"unmatched_source", lost_source},
                                        {"unmatched_target", lost_target},
                                        {"caption", caption}}
                     .dump(2)
              << "\n";
  } else {
    report_written(global,
                   fmt::format("{} → {}, {} matches", source.name, target.name, join_shared_parts(correspondence).matches.size()),
                   o.common.out, list);
    std::cout << fmt::format("unmatched source: {}\nunmatched target: {}\n",
                             lost_source.empty() ? "-" : fmt::format("{}", fmt::join(lost_source, " ")),
                             lost_target.empty() ? "-" : fmt::format("{}", fmt::join(lost_target, " ")));
    for (const auto& line : caption) std::cout << line << "\n";
  }
  return kExitOk;
}

int run_heatmap(const HeatmapRenderOptions& o, const GlobalOptions& global) {
  const auto reader = storage::StoreReader::open(o.store);
  HeatmapPictureOptions defaults;
  set_size(o.common, defaults.width, defaults.height);
  std::string ordering;
  const DrawList list = store_heatmap(*reader, defaults.width, defaults.height, ordering);
  storage::write_picture(list, o.common.out);
  report_written(global, fmt::format("distance heatmap of {} shapes ordered by {}", reader->shape_count(), ordering),
                 o.common.out, list);
  return kExitOk;
}

int run_blend(const BlendRenderOptions& o, const GlobalOptions& global) {
  const auto runs = blend_run_folders(o.dir, o.run);
  const storage::BlendReader reader = find_blend_run(runs, o.dir, o.pair[0], o.pair[1]);
  BlendStripOptions options{.drawing = drawing_options(o.common)};
  options.columns = o.columns;
  if (o.common.size.size() == 2) {
    options.cell_width = o.common.size[0];
    options.cell_height = o.common.size[1];
  }
  std::vector<BlendStripFrame> frames;
  std::uint32_t path = 0;
  if (o.distinct) {
    frames = distinct_frames(reader);
    options.title =
        fmt::format("{} -> {}: the {} distinct in-betweens", reader.source_name(), reader.target_name(), frames.size() - 2);
  } else {
    if (reader.ranking().empty() && o.path < 0)
      throw NotFound(fmt::format("blend {} -> {}: no path was committed", reader.source_name(), reader.target_name()));
    path = o.path >= 0 ? static_cast<std::uint32_t>(o.path) : reader.ranking().front();
    frames = path_frames(reader, path);
    options.title = fmt::format("{} -> {}: path {}", reader.source_name(), reader.target_name(), path);
    options.caption.push_back(path_summary(reader, path));
  }
  options.caption.push_back(
      "deviations: g = global symmetry, s = group symmetry, c = contact (metres; - = not checked); #i = sample index on the "
      "path");
  const DrawList list = blend_strip_picture(frames, options);
  storage::write_picture(list, o.common.out);
  std::size_t kept = 0, rejected = 0;
  for (const auto& f : frames) {
    kept += f.kind == StripFrameKind::Kept ? 1 : 0;
    rejected += f.kind == StripFrameKind::Rejected ? 1 : 0;
  }
  if (global.json) {
    nlohmann::ordered_json j{
        {"picture", "blend"},     {"out", o.common.out}, {"source", reader.source_name()}, {"target", reader.target_name()},
        {"distinct", o.distinct}, {"kept", kept},        {"rejected", rejected},           {"width", list.width},
        {"height", list.height}};
    if (!o.distinct) j["path"] = path;
    std::cout << j.dump(2) << "\n";
  } else {
    report_written(global,
                   o.distinct
                       ? fmt::format("{} distinct in-betweens of {} -> {}", kept, reader.source_name(), reader.target_name())
                       : fmt::format("path {} of {} -> {}: {} kept, {} rejected", path, reader.source_name(),
                                     reader.target_name(), kept, rejected),
                   o.common.out, list);
  }
  return kExitOk;
}

int run_map(const MapRenderOptions& o, const GlobalOptions& global) {
  const auto manifest = storage::read_allpairs_manifest(o.store);
  const auto analysis = storage::AnalysisReader::open(o.store);
  int width = 1200, height = 1000;
  set_size(o.common, width, height);
  const DrawList list = store_map(*analysis, manifest, width, height);
  storage::write_picture(list, o.common.out);
  report_written(global, fmt::format("exploration map of {} shapes", analysis->shape_count()), o.common.out, list);
  return kExitOk;
}

/// One PNG per store shape, OUT/<name>.png, drawn on `threads` workers in chunks; the progress line
/// is drawn between chunks by this thread. Every file depends on its shape alone, so the output is
/// byte-identical at any thread count.
int run_thumbnails(const ThumbnailRenderOptions& o, const GlobalOptions& global) {
  const auto manifest = storage::read_allpairs_manifest(o.store);
  const std::filesystem::path out_dir = o.common.out;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw CannotCreate("thumbnails: cannot create " + out_dir.string() + ": " + ec.message());
  ShapePictureOptions options{.width = 256, .height = 256, .drawing = drawing_options(o.common)};
  set_size(o.common, options.width, options.height);
  const scheduler::LocalExecutor executor(o.threads);
  const std::size_t n = manifest.shapes.size();
  scheduler::ProgressReporter progress(
      n, 0, {.is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = o.quiet || global.json, .unit = "thumbnails"});
  const auto start = std::chrono::steady_clock::now();
  const std::size_t chunk = 8 * executor.threads();
  for (std::size_t first = 0; first < n; first += chunk) {
    const std::size_t count = std::min(chunk, n - first);
    executor.for_each_index(count, [&](std::size_t k) {
      const auto& shape = manifest.shapes[first + k];
      const StructureGraph graph = storage::parse_native_graph(shape.graph_json, shape.name);
      storage::write_picture(shape_picture(graph, options), out_dir / (shape.name + ".png"));
    });
    progress.update(first + count);
  }
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (global.json)
    std::cout << nlohmann::ordered_json{{"thumbnails", n},
                                        {"out", o.common.out},
                                        {"threads", executor.threads()},
                                        {"seconds", seconds}}
                     .dump(2)
              << "\n";
  else
    std::cout << fmt::format("wrote {} thumbnails ({} × {} px) to {} in {:.1f} s on {} threads\n", n, options.width,
                             options.height, o.common.out, seconds, executor.threads());
  return kExitOk;
}

void add_common_flags(CLI::App* cmd, RenderOptions& o, bool has_view, bool out_required = true) {
  CLI::Option* out = cmd->add_option("--out", o.out, "Output picture: .png, .svg or .pdf (thumbnails: the folder)");
  if (out_required) out->required();
  cmd->add_option("--size", o.size, "Picture size W H in pixels")->expected(2)->check(CLI::Range(64, 16384));
  if (!has_view) return;
  cmd->add_option("--view", o.view, "iso, front, side or top")
      ->check(CLI::IsMember({"iso", "front", "side", "top"}))
      ->capture_default_str();
  cmd->add_flag("--labels", o.labels, "Label each part with its id");
}

void check_out(const RenderOptions& o, const char* command) {
  if (!storage::image_format_for(o.out))
    throw CLI::ValidationError(command, "--out " + o.out + ": unknown picture extension (expected .png, .svg or .pdf)");
}

}  // namespace

void add_render_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  CLI::App* render = app.add_subcommand(
      "render", "Pictures (PNG, SVG or PDF) of a shape, a correspondence, a blend path, a store's distance matrix or its map");
  render->require_subcommand(0, 1);

  auto shape = std::make_shared<ShapeRenderOptions>();
  render->add_option("shape", shape->shape, "Shape file (.xml or .json)");
  add_common_flags(render, shape->common, true, false);
  render->footer(examples(
      {"topomorph render ../shared/data/topoblend-CB1_CB2/Source/SimpleChair1.xml --out chair.png --labels",
       "topomorph render SHAPE.json --view front --size 512 512 --out shape.svg",
       "topomorph render correspondence SRC.xml TGT.xml --out pair.png", "topomorph render heatmap RESULTS --out distances.png",
       "topomorph render blend ab.blend --pair a b --out strip.png", "topomorph render map RESULTS --out map.svg"}));

  auto pair = std::make_shared<CorrespondenceRenderOptions>();
  CLI::App* corr = render->add_subcommand(
      "correspondence", "Two shapes side by side, each match in one colour on both sides, unmatched parts grey and listed");
  corr->add_option("shapes", pair->shapes, "SRC TGT shape files")->expected(2)->required();
  corr->add_option("--from", pair->from, "A correspondence JSON (topomorph --json correspond); default: run GeoTopo");
  add_common_flags(corr, pair->common, true);
  add_geotopo_flags(corr, pair->geotopo);
  corr->footer(
      examples({"topomorph render correspondence ../shared/data/topoblend-CB1_CB2/Source/SimpleChair1.xml "
                "../shared/data/topoblend-CB1_CB2/Target/shortChair01.xml --out pair.png",
                "topomorph render correspondence SRC.xml TGT.xml --from pred.json --out pair.svg"}));
  corr->callback([pair, &global, &action] {
    check_out(pair->common, "render correspondence");
    action = [pair, &global] { return run_correspondence(*pair, global); };
  });

  auto heat = std::make_shared<HeatmapRenderOptions>();
  CLI::App* heatmap =
      render->add_subcommand("heatmap", "A store's distance matrix ordered by category (or cluster), with a colour bar");
  heatmap->add_option("store", heat->store, "Result store folder (topomorph allpairs --out)")->required();
  add_common_flags(heatmap, heat->common, false);
  heatmap->callback([heat, &global, &action] {
    check_out(heat->common, "render heatmap");
    action = [heat, &global] { return run_heatmap(*heat, global); };
  });

  auto strip = std::make_shared<BlendRenderOptions>();
  CLI::App* blend = render->add_subcommand(
      "blend", "A blend path's in-betweens as a strip (t, filter deviations, kept / rejected), or the pair's distinct ones");
  blend->add_option("dir", strip->dir, "Blend run folder (topomorph blend --out) or a store with blend runs (RESULTS/blends/)")
      ->required();
  blend->add_option("--pair", strip->pair, "Source and target shape names A B")->expected(2)->required();
  blend->add_option("--path", strip->path, "Path index P (default: the best-ranked path)")->check(CLI::NonNegativeNumber);
  blend->add_flag("--distinct", strip->distinct, "The pair's k distinct in-betweens instead of one path");
  blend->add_option("--run", strip->run, "In a store: the run folder RESULTS/blends/NAME");
  blend->add_option("--columns", strip->columns, "Cells per row (more wrap)")->check(CLI::Range(1, 64))->capture_default_str();
  add_common_flags(blend, strip->common, true);
  blend->get_option("--size")->description("Cell size W H in pixels (default 220 250)");
  blend->footer(examples({"topomorph render blend ab.blend --pair a b --out strip.png",
                          "topomorph render blend ab.blend --pair a b --path 3 --out path3.svg",
                          "topomorph render blend ab.blend --pair a b --distinct --out distinct.png"}));
  blend->callback([strip, &global, &action] {
    check_out(strip->common, "render blend");
    if (strip->distinct && strip->path >= 0)
      throw CLI::ValidationError("render blend", "--path and --distinct exclude each other");
    action = [strip, &global] { return run_blend(*strip, global); };
  });

  auto map = std::make_shared<MapRenderOptions>();
  CLI::App* map_cmd = render->add_subcommand(
      "map", "A store's exploration map (topomorph analyze --embedding): the MDS embedding, its edges, a thumbnail per shape");
  map_cmd->add_option("store", map->store, "Result store folder with an analysis (topomorph analyze RESULTS --embedding)")
      ->required();
  add_common_flags(map_cmd, map->common, false);
  map_cmd->footer(examples({"topomorph render map RESULTS --out map.svg"}));
  map_cmd->callback([map, &global, &action] {
    check_out(map->common, "render map");
    action = [map, &global] { return run_map(*map, global); };
  });

  auto thumbs = std::make_shared<ThumbnailRenderOptions>();
  CLI::App* thumbnails = render->add_subcommand("thumbnails", "One PNG per shape of a store, OUT/<name>.png, drawn in parallel");
  thumbnails->add_option("store", thumbs->store, "Result store folder (topomorph allpairs --out)")->required();
  add_common_flags(thumbnails, thumbs->common, true);
  thumbnails->add_option("--threads", thumbs->threads, "Worker threads (0 = every core)")->capture_default_str();
  thumbnails->add_flag("--quiet", thumbs->quiet, "No progress line");
  thumbnails->footer(examples({"topomorph render thumbnails RESULTS --out thumbs --size 192 192"}));
  thumbnails->callback([thumbs, &global, &action] { action = [thumbs, &global] { return run_thumbnails(*thumbs, global); }; });

  render->callback([render, shape, &global, &action] {
    if (!render->get_subcommands().empty()) return;  // a picture kind was chosen; it set the action
    if (shape->shape.empty())
      throw CLI::ValidationError(
          "render", "expected SHAPE (or: correspondence SRC TGT, heatmap RESULTS, blend DIR, map RESULTS, thumbnails RESULTS)");
    if (shape->common.out.empty()) throw CLI::ValidationError("render", "--out is required");
    check_out(shape->common, "render");
    action = [shape, &global] { return run_shape(*shape, global); };
  });
}

}  // namespace topomorph::engine
