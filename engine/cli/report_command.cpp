// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph report RESULTS --out DIR` — a self-contained static HTML report of a store:
// run summary, per-category retrieval and part precision / recall, the distance heatmap, a
// nearest-neighbour gallery, correspondence pictures, blend strips and the exploration map. The
// pictures are drawn in parallel on local cores (scheduler::LocalExecutor) with a progress line;
// each depends on its own inputs only, so the report is the same at any thread count.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/render/pictures.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/picture_sources.h"
#include "scheduler/local_executor.h"
#include "scheduler/progress.h"
#include "storage/analysis_store.h"
#include "storage/cairo_canvas.h"
#include "storage/native_graph.h"
#include "storage/pair_record.h"
#include "storage/report_html.h"
#include "storage/result_schema.h"
#include "storage/store_reader.h"

namespace topomorph::engine {
namespace {
namespace fs = std::filesystem;

struct ReportOptions {
  std::string store;
  std::string out;
  std::vector<std::string> pairs;       ///< "A:B"; empty = the nearest shape of each k-medoid
  std::vector<std::string> blend_runs;  ///< more blend run folders (or stores) beside RESULTS/blends/
  std::size_t neighbours = 4;           ///< per gallery row
  std::size_t gallery = 40;             ///< gallery rows (queries), 0 = every shape
  std::size_t max_paths = 1;            ///< blend strips per run (best paths)
  int thumbnail = 160;                  ///< thumbnail side, pixels
  std::size_t threads = 0;
  bool quiet = false;
};

/// A picture to draw into the report folder; `draw` reads only thread-safe inputs.
struct PictureJob {
  std::string file;  ///< relative to the report folder
  std::function<DrawList()> draw;
  int width = 0, height = 0;  ///< filled in when drawn
};

std::string number(double v, int digits = 4) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-"); }

/// A shape name as a file name: bytes that are not [A-Za-z0-9._-] become '_', and the shape id
/// keeps names apart that map alike.
std::string file_stem(const std::string& name, std::uint32_t id) {
  std::string out;
  for (const char c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    out += plain ? c : '_';
  }
  return fmt::format("{:05}-{}", id, out.substr(0, 80));
}

Correspondence correspondence_from(const std::vector<PartPair>& pairs, bool swap) {
  Correspondence c;
  for (const auto& [s, t] : pairs)
    c.matches.push_back(PartMatch{.source = {swap ? t : s}, .target = {swap ? s : t}, .origin = MatchOrigin::Given});
  return c;
}

/// The nearest other shape of `i` by the store's distance; nullopt when no pair of i is computed.
std::optional<std::uint32_t> nearest_of(const storage::StoreReader& reader, std::uint32_t i) {
  const auto row = reader.distance_row(i);
  std::optional<std::uint32_t> best;
  for (std::uint32_t j = 0; j < row.size(); ++j)
    if (j != i && std::isfinite(row[j]) && (!best || row[j] < row[*best])) best = j;
  return best;
}

std::pair<std::uint32_t, std::uint32_t> parse_pair(const storage::StoreReader& reader, const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
    throw InvalidInput("--pairs " + spec + ": expected A:B (two shape names of the store)");
  const std::uint32_t a = reader.shape_id(spec.substr(0, colon));
  const std::uint32_t b = reader.shape_id(spec.substr(colon + 1));
  if (a == b) throw InvalidInput("--pairs " + spec + ": a shape with itself");
  return {a, b};
}

int run_report(const ReportOptions& o, const GlobalOptions& global) {
  const auto start = std::chrono::steady_clock::now();
  const auto reader = storage::StoreReader::open(o.store);
  const storage::AllPairsManifest& manifest = reader->manifest();
  if (reader->pairs_committed() == 0)
    throw NotFound("store " + o.store + " has no computed pairs yet (run `topomorph allpairs` into it first)");
  const std::uint32_t n = reader->shape_count();
  std::unique_ptr<storage::AnalysisReader> analysis;
  std::string analysis_note;
  try {
    analysis = storage::AnalysisReader::open(o.store);
  } catch (const MissingInput& e) {
    analysis_note = e.what();
  }
  const bool has_map = analysis && analysis->manifest().has(storage::schema::kAnalysisEmbedding);

  const fs::path out_dir = o.out;
  for (const char* sub : {"", "thumbs", "pairs", "blends"}) {
    std::error_code ec;
    fs::create_directories(out_dir / sub, ec);
    if (ec) throw CannotCreate("report: cannot create " + (out_dir / sub).string() + ": " + ec.message());
  }

  std::vector<StructureGraph> graphs;
  graphs.reserve(n);
  for (const auto& s : manifest.shapes) graphs.push_back(storage::parse_native_graph(s.graph_json, s.name));
  std::vector<std::string> stems;
  for (std::uint32_t i = 0; i < n; ++i) stems.push_back(file_stem(manifest.shapes[i].name, i));

  std::vector<PictureJob> jobs;
  storage::ReportDocument doc;
  doc.title = fmt::format("topomorph report: {}",
                          fs::path(o.store).filename().string().empty() ? o.store : fs::path(o.store).filename().string());
  doc.subtitle = manifest.description();

  // ---- summary
  const std::vector<std::string> categories = known_categories(manifest);
  {
    storage::ReportSection s{.id = "summary", .title = "Run summary"};
    storage::ReportFacts facts;
    facts.items.emplace_back("store", o.store);
    facts.items.emplace_back(
        "shapes", std::to_string(n) + (manifest.skipped.empty() ? "" : fmt::format(" ({} skipped)", manifest.skipped.size())));
    facts.items.emplace_back("method", manifest.method);
    facts.items.emplace_back("seed", std::to_string(manifest.seed));
    facts.items.emplace_back("pairs", fmt::format("{} of {} computed, {} failed", reader->pairs_committed(), reader->pair_total(),
                                                  reader->pairs_failed()));
    std::vector<std::string> distinct_categories;
    for (const auto& c : categories)
      if (std::find(distinct_categories.begin(), distinct_categories.end(), c) == distinct_categories.end())
        distinct_categories.push_back(c);
    facts.items.emplace_back("categories", distinct_categories.empty() ? std::string("not known")
                                                                       : fmt::format("{}", fmt::join(distinct_categories, ", ")));
    facts.items.emplace_back(
        "analysis",
        analysis ? fmt::format("{} (distance {})", fmt::join(analysis->manifest().analyses, ", "), analysis->manifest().distance)
                 : analysis_note);
    facts.items.emplace_back("tool version", manifest.tool_version);
    s.blocks.emplace_back(std::move(facts));
    doc.sections.push_back(std::move(s));
  }

  // ---- per-category retrieval and part precision / recall
  if (analysis && !analysis->shapes().category_names.empty()) {
    storage::ReportSection s{.id = "categories", .title = "Per-category retrieval and part precision / recall"};
    const auto& names = analysis->shapes().category_names;
    const auto category_name = [&](std::uint32_t c) {
      return c == storage::schema::kNoCategory ? std::string("all") : c < names.size() ? names[c] : std::to_string(c);
    };
    std::vector<std::uint32_t> members(names.size(), 0);
    for (const std::uint32_t c : analysis->shapes().category)
      if (c < members.size()) ++members[c];
    if (!analysis->retrieval().empty()) {
      storage::ReportTable t{
          .caption = fmt::format("Retrieval by distance (k = {})", analysis->retrieval_k()),
          .header = {"distance", "category", "queries", "1-NN accuracy", fmt::format("P@{}", analysis->retrieval_k())},
          .numeric = {false, false, true, true, true}};
      for (const auto& r : analysis->retrieval())
        t.rows.push_back({std::string(r.distance, strnlen(r.distance, storage::schema::kDistanceNameLength)),
                          category_name(r.category), std::to_string(r.queries), number(r.nearest_accuracy, 3),
                          number(r.precision_at_k, 3)});
      s.blocks.emplace_back(std::move(t));
    }
    if (!analysis->parts().scores.empty()) {
      storage::ReportTable t{.caption = "Co-analysis part classes: coarse precision / recall of the correspondence they imply",
                             .header = {"category", "shapes", "pairs scored", "precision", "recall"},
                             .numeric = {false, true, true, true, true}};
      for (const auto& r : analysis->parts().scores)
        t.rows.push_back({r.category == storage::schema::kNoCategory ? std::string("mean") : category_name(r.category),
                          r.category < members.size() ? std::to_string(members[r.category]) : std::string("-"),
                          std::to_string(r.pairs), number(r.precision, 3), number(r.recall, 3)});
      s.blocks.emplace_back(std::move(t));
    }
    if (s.blocks.empty())
      s.blocks.emplace_back(
          storage::ReportParagraph{"The analysis ran without retrieval or part classes (`topomorph analyze --parts`)."});
    doc.sections.push_back(std::move(s));
  } else {
    doc.sections.push_back(
        {.id = "categories",
         .title = "Per-category retrieval and part precision / recall",
         .blocks = {storage::ReportParagraph{
             analysis ? "The store's shapes carry no category labels, so there is nothing to score per category."
                      : "No analysis yet: run `topomorph analyze " + o.store + "` for these tables."}}});
  }

  // ---- heatmap
  {
    const std::string ordering = categories.empty() ? "cluster" : "category";
    jobs.push_back({.file = "heatmap.png", .draw = [&reader] {
                      std::string unused;
                      return store_heatmap(*reader, 900, 800, unused);
                    }});
    doc.sections.push_back(
        {.id = "heatmap",
         .title = "Distance heatmap",
         .blocks = {storage::ReportImage{
             .file = "heatmap.png",
             .alt = "distance matrix heatmap",
             .caption = fmt::format("The correspondence distances ordered by {}; grey = not computed.", ordering)}}});
  }

  // ---- thumbnails (one per shape in the gallery)
  const ShapePictureOptions thumb_options{.width = o.thumbnail, .height = o.thumbnail};
  std::vector<bool> needs_thumb(n, false);
  const auto thumb_file = [&](std::uint32_t i) { return "thumbs/" + stems[i] + ".png"; };

  // ---- nearest-neighbour gallery
  {
    storage::ReportSection s{.id = "neighbours", .title = "Nearest neighbours"};
    const std::uint32_t rows = o.gallery == 0 ? n : static_cast<std::uint32_t>(std::min<std::size_t>(o.gallery, n));
    s.blocks.emplace_back(storage::ReportParagraph{
        fmt::format("Each shape of the first {} of {} with its {} nearest shapes by correspondence distance (closest first).",
                    rows, n, o.neighbours)});
    for (std::uint32_t i = 0; i < rows; ++i) {
      const auto row = reader->distance_row(i);
      std::vector<std::uint32_t> others;
      for (std::uint32_t j = 0; j < n; ++j)
        if (j != i && std::isfinite(row[j])) others.push_back(j);
      std::stable_sort(others.begin(), others.end(), [&](std::uint32_t a, std::uint32_t b) { return row[a] < row[b]; });
      if (others.size() > o.neighbours) others.resize(o.neighbours);
      storage::ReportGalleryRow g{.label = manifest.shapes[i].name};
      needs_thumb[i] = true;
      g.images.push_back({.file = thumb_file(i),
                          .alt = manifest.shapes[i].name,
                          .caption = "query",
                          .width = o.thumbnail,
                          .height = o.thumbnail});
      for (const std::uint32_t j : others) {
        needs_thumb[j] = true;
        g.images.push_back({.file = thumb_file(j),
                            .alt = manifest.shapes[j].name,
                            .caption = fmt::format("{} ({})", manifest.shapes[j].name, number(row[j], 3)),
                            .width = o.thumbnail,
                            .height = o.thumbnail});
      }
      s.blocks.emplace_back(std::move(g));
    }
    doc.sections.push_back(std::move(s));
  }

  // ---- correspondences
  {
    storage::ReportSection s{.id = "correspondences", .title = "Correspondences"};
    std::vector<std::pair<std::uint32_t, std::uint32_t>> chosen;
    std::string why;
    if (!o.pairs.empty()) {
      for (const auto& spec : o.pairs) chosen.push_back(parse_pair(*reader, spec));
      why = "The pairs asked for (--pairs).";
    } else {
      std::vector<std::uint32_t> centres;
      if (analysis && !analysis->k_medoids().medoids.empty()) {
        centres = analysis->k_medoids().medoids;
        why = "Each k-medoid with its nearest shape.";
      } else {
        for (std::uint32_t k = 0; k < std::min<std::uint32_t>(6, n); ++k)
          centres.push_back(k * n / std::min<std::uint32_t>(6, n));
        why = "Shapes spread over the collection, each with its nearest shape (no k-medoids: run `topomorph analyze`).";
      }
      if (centres.size() > 8) centres.resize(8);
      for (const std::uint32_t c : centres)
        if (const auto j = nearest_of(*reader, c)) chosen.emplace_back(c, *j);
    }
    s.blocks.emplace_back(storage::ReportParagraph{why + " Each match has one colour on both sides; unmatched parts are grey."});
    for (const auto& [a, b] : chosen) {
      const auto record = reader->pair(a, b);
      const std::string title = manifest.shapes[a].name + " → " + manifest.shapes[b].name;
      if (!record || !record->ok) {
        s.blocks.emplace_back(
            storage::ReportParagraph{title + ": " + (!record ? std::string("not computed") : "failed: " + record->error)});
        continue;
      }
      const Correspondence correspondence = correspondence_from(storage::correspondence_pairs(*record), a > b);
      std::vector<std::string> caption{fmt::format("{} energy {} (forward {}, backward {}); direction {}", manifest.method,
                                                   number(record->energy), number(record->energy_forward),
                                                   number(record->energy_backward), record->reversed ? "backward" : "forward")};
      const std::string file = "pairs/" + stems[a] + "--" + stems[b] + ".png";
      jobs.push_back({.file = file, .draw = [&graphs, a = a, b = b, correspondence, caption] {
                        return correspondence_picture(graphs[a], graphs[b], correspondence,
                                                      {.width = 1200, .height = 640, .caption = caption});
                      }});
      s.blocks.emplace_back(storage::ReportImage{.file = file, .alt = title, .caption = title + ": " + caption.front()});
    }
    doc.sections.push_back(std::move(s));
  }

  // ---- blends
  {
    storage::ReportSection s{.id = "blends", .title = "Blends"};
    std::vector<fs::path> runs = blend_run_folders(o.store);
    for (const auto& extra : o.blend_runs)
      for (const auto& run : blend_run_folders(extra)) runs.push_back(run);
    if (runs.empty())
      s.blocks.emplace_back(
          storage::ReportParagraph{"No blend runs in this store (`topomorph blends " + o.store + "` makes them)."});
    const std::vector<BlendRunPair> pairs = blend_run_pairs(runs);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const BlendRunPair& run = pairs[k];
      const std::string name = run.run.filename().string();
      try {
        if (!run.error.empty()) throw InvalidInput(run.error);
        const storage::BlendReader opened = open_blend_run(run.run, run.source, run.target);
        const std::string pair = opened.source_name() + " → " + opened.target_name();
        const std::string stem = file_stem(name, static_cast<std::uint32_t>(k));
        std::size_t shown = 0;
        for (const std::uint32_t path : opened.ranking()) {
          if (shown == o.max_paths) break;
          if (!opened.paths()[path].ok) continue;
          BlendStripOptions options{.columns = 10};
          options.title = fmt::format("{}: path {} (rank {})", pair, path, opened.paths()[path].rank);
          options.caption.push_back(path_summary(opened, path));
          const std::string file = fmt::format("blends/{}-path{}.png", stem, path);
          jobs.push_back({.file = file, .draw = [frames = path_frames(opened, path), options] {
                            return blend_strip_picture(frames, options);
                          }});
          s.blocks.emplace_back(storage::ReportImage{.file = file,
                                                     .alt = pair + " path " + std::to_string(path),
                                                     .caption = fmt::format("run {}: {}", name, path_summary(opened, path))});
          ++shown;
        }
        if (!opened.distinct().empty()) {
          BlendStripOptions options{.columns = 10};
          options.title = fmt::format("{}: the distinct in-betweens", pair);
          const std::string file = fmt::format("blends/{}-distinct.png", stem);
          jobs.push_back({.file = file,
                          .draw = [frames = distinct_frames(opened), options] { return blend_strip_picture(frames, options); }});
          s.blocks.emplace_back(storage::ReportImage{
              .file = file,
              .alt = pair + " distinct in-betweens",
              .caption = fmt::format("run {}: the pair's {} distinct in-betweens (k-medoids over the kept ones)", name,
                                     opened.distinct().size())});
        }
        if (shown == 0 && opened.distinct().empty())
          s.blocks.emplace_back(storage::ReportParagraph{fmt::format("run {} ({}): no path kept an in-between", name, pair)});
      } catch (const Error& e) {
        s.blocks.emplace_back(storage::ReportParagraph{fmt::format("run {}: cannot be shown: {}", name, e.what())});
      }
    }
    doc.sections.push_back(std::move(s));
  }

  // ---- exploration map
  if (has_map) {
    jobs.push_back({.file = "map.png", .draw = [&analysis, &manifest] { return store_map(*analysis, manifest, 1200, 1000); }});
    doc.sections.push_back(
        {.id = "map",
         .title = "Exploration map",
         .blocks = {storage::ReportImage{
             .file = "map.png",
             .alt = "exploration map",
             .caption = "Classical MDS of the collection distances with the Delaunay edges below the threshold; "
                        "every shape at its point, k-medoids framed black."}}});
  } else {
    doc.sections.push_back(
        {.id = "map",
         .title = "Exploration map",
         .blocks = {storage::ReportParagraph{"No exploration map yet: run `topomorph analyze " + o.store + " --embedding`."}}});
  }

  for (std::uint32_t i = 0; i < n; ++i)
    if (needs_thumb[i])
      jobs.push_back(
          {.file = thumb_file(i), .draw = [&graphs, &thumb_options, i] { return shape_picture(graphs[i], thumb_options); }});

  // ---- draw in parallel, in chunks, the progress line between chunks
  const scheduler::LocalExecutor executor(o.threads);
  scheduler::ProgressReporter progress(
      jobs.size(), 0,
      {.is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = o.quiet || global.json, .unit = "pictures"});
  const std::size_t chunk = 4 * executor.threads();
  for (std::size_t first = 0; first < jobs.size(); first += chunk) {
    const std::size_t count = std::min(chunk, jobs.size() - first);
    executor.for_each_index(count, [&](std::size_t k) {
      PictureJob& job = jobs[first + k];
      const DrawList list = job.draw();
      job.width = list.width;
      job.height = list.height;
      storage::write_picture(list, out_dir / job.file);
    });
    progress.update(first + count);
  }
  progress.finish();

  // Figures carry their drawn size, so the page reserves their space before they load.
  for (auto& section : doc.sections)
    for (auto& block : section.blocks)
      if (auto* image = std::get_if<storage::ReportImage>(&block))
        for (const auto& job : jobs)
          if (job.file == image->file) {
            image->width = job.width;
            image->height = job.height;
          }
  storage::write_report(doc, out_dir);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const fs::path index = out_dir / "index.html";
  if (global.json)
    std::cout << nlohmann::ordered_json{{"report", index.string()},
                                        {"shapes", n},
                                        {"pictures", jobs.size()},
                                        {"threads", executor.threads()},
                                        {"seconds", seconds}}
                     .dump(2)
              << "\n";
  else
    std::cout << fmt::format("wrote the report of {} shapes ({} pictures) in {:.1f} s on {} threads: open {}\n", n, jobs.size(),
                             seconds, executor.threads(), index.string());
  return kExitOk;
}

}  // namespace

void add_report_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "A self-contained HTML report of a store: summary, P/R tables, heatmap, neighbours, correspondences, blends, map");
  cmd->add_option("store", o->store, "Result store folder (topomorph allpairs --out)")->required();
  cmd->add_option("--out", o->out, "Report folder (created): index.html, style.css and the pictures")->required();
  cmd->add_option("--pairs", o->pairs, "Correspondence pictures of these pairs A:B (default: each k-medoid and its nearest)")
      ->delimiter(',');
  cmd->add_option("--blend-run", o->blend_runs, "A blend run folder (topomorph blend --out) to show too; repeatable");
  cmd->add_option("--neighbours", o->neighbours, "Nearest shapes per gallery row")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  cmd->add_option("--gallery", o->gallery, "Gallery rows: the first N shapes (0 = every shape)")->capture_default_str();
  cmd->add_option("--blend-paths", o->max_paths, "Blend strips per blend run (its best paths)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--thumbnail", o->thumbnail, "Thumbnail side in pixels")->check(CLI::Range(64, 1024))->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads drawing the pictures (0 = every core)")
      ->check(thread_count())
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->footer(examples({"topomorph report RESULTS --out report",
                        "topomorph report RESULTS --out report --pairs chair_000:chair_001,table_000:table_002"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_report(*o, global); }; });
}

}  // namespace topomorph::engine
