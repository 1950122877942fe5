// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph blend SRC TGT --out DIR` (N paths × b* in-betweens of one pair, filtered,
// ranked, k distinct marked, into a crash-safe blend run folder), `topomorph blend-at SRC TGT --t T
// --out FILE` (the default schedule's in-between, or part blending) and `topomorph blend-show DIR`
// (what a blend run holds; one in-between's graph).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/blend/blend_order.h"
#include "core/blend/part_blend.h"
#include "core/blend/select_distinct.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "engine/cli/blend_run.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "scheduler/interrupt.h"
#include "scheduler/mpi_session.h"
#include "scheduler/progress.h"
#include "scheduler/task_dispatcher.h"
#include "storage/blend_provenance.h"
#include "storage/blend_reader.h"
#include "storage/blend_store.h"
#include "storage/correspondence_json.h"
#include "storage/correspondence_txt.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "storage/shape_io.h"
#include "workers/blend_task.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

namespace {

/// Exit code of a blend run in which some paths failed (recorded in blends.h5 with their messages),
/// as allpairs' kExitSomePairsFailed.
constexpr int kExitSomePathsFailed = 2;

struct BlendInputs {
  StructureGraph source, target;
  Correspondence correspondence;
  std::string origin;  ///< "geotopo" or the correspondence file
};

/// The pair and its correspondence: GeoTopo's correspond() with its defaults, the authors'
/// correspondence.txt (.txt), or our correspondence JSON (.json). Unknown part names are errors
/// naming the shape and the part (NotFound / FormatError: exit 65).
BlendInputs load_blend_inputs(const fs::path& source, const fs::path& target, const fs::path& correspondence) {
  BlendInputs in;
  const storage::ReadShapeOptions read{.load_meshes = true, .require_meshes = false};
  in.source = storage::read_shape(source, read);
  in.target = storage::read_shape(target, read);
  if (correspondence.empty()) {
    in.origin = storage::kGeoTopoCorrespondence;
    in.correspondence = correspond(in.source, in.target).correspondence;
    return in;
  }
  in.origin = correspondence.string();
  const std::string ext = correspondence.extension().string();
  if (ext == ".txt") {
    in.correspondence = resolve_names(storage::read_correspondence_txt(correspondence), in.source, in.target);
  } else if (ext == ".json") {
    const storage::CorrespondenceDocument doc = storage::read_correspondence_json(correspondence);
    if (doc.error) throw InvalidInput(correspondence.string() + ": records a failed correspondence (" + *doc.error + ")");
    for (const auto& [s, t] : storage::resolve_pairs(doc, in.source, in.target, correspondence.string()))
      in.correspondence.matches.push_back({{s}, {t}, MatchOrigin::Given});
  } else {
    throw InvalidInput(correspondence.string() +
                       ": unknown correspondence format (expected the authors' correspondence.txt or our .json)");
  }
  return in;
}

// ---- blend ----------------------------------------------------------------------------------------

struct BlendCommandOptions : BlendRunOptions {
  fs::path source, target, out, correspondence;
};

storage::BlendManifest make_manifest(const BlendCommandOptions& o, const BlendInputs& in, const BlendPlan& plan) {
  storage::BlendManifest m = make_blend_run_manifest(plan.options(), o.seed, o.paths, o.inbetweens, o.distinct);
  m.pair_selection = "blend " + o.source.string() + " " + o.target.string();
  m.pairs.push_back(make_blend_pair_manifest(m, in.source, o.source.string(), in.target, o.target.string(), in.correspondence,
                                             in.origin, &plan, ""));
  return m;
}

int blend_action(const BlendCommandOptions& o, const GlobalOptions& global) {
  const scheduler::MpiSession session;
  scheduler::install_interrupt_handlers();
  if (!session.is_master()) spdlog::set_level(spdlog::level::warn);
  // Every rank reads the pair and prepares its plan (deterministic, so all ranks agree).
  const BlendInputs in = load_blend_inputs(o.source, o.target, o.correspondence);
  const workers::BlendParameters parameters = blend_parameters(o);
  const workers::PreparedBlendPair pair = workers::prepare_blend_pair(in.source, in.target, in.correspondence, parameters);
  if (!pair.plan) throw InvalidInput(pair.error);

  std::optional<storage::BlendStore> store;
  scheduler::ShardPlan plan;
  int status = 0;
  if (session.is_master()) {
    try {
      store.emplace(storage::BlendStore::open(o.out, make_manifest(o, in, *pair.plan), o.resume));
      for (const auto& lost : store->lost())
        spdlog::warn("{}: {}; its {} paths are computed again", lost.file, lost.reason, lost.records);
      std::vector<std::uint64_t> pending_tasks;
      for (std::uint64_t p = 0; p < o.paths; ++p)
        if (!store->is_committed(p)) pending_tasks.push_back(p);
      plan = scheduler::make_shard_plan(pending_tasks, o.paths, 1);
    } catch (...) {
      status = 1;
      (void)session.broadcast(status);
      throw;
    }
  }
  if (session.broadcast(status) != 0) throw StoreError("rank 0 could not open the blend run (see its message)");
  if (session.is_master())
    spdlog::info("{} -> {}: {} augmented nodes, {} ops; {} paths x {} in-betweens, {} committed before; correspondence {}",
                 in.source.name, in.target.name, pair.plan->graph().nodes.size(), pair.plan->ops().size(), o.paths, o.inbetweens,
                 store->committed_count(), in.origin);

  const scheduler::RunSummary run = run_blend_tasks(
      session, plan, store ? &*store : nullptr, [&pair](std::uint64_t) -> const workers::PreparedBlendPair& { return pair; },
      parameters, o, global);
  if (!session.is_master()) return kExitOk;
  if (run.interrupted) {
    spdlog::warn("interrupted: {} paths committed; rerun with --resume to finish", run.tasks_before + run.tasks_done);
    return kExitTempFail;
  }
  const std::vector<storage::BlendRecord> records = store->records();
  const storage::BlendSelection selection = select_from_records(records, o.distinct);
  store->consolidate([&](std::uint32_t, const std::vector<storage::BlendRecord>&) { return selection; });

  std::size_t kept = 0, sampled = 0, failed = 0;
  for (const auto& r : records) {
    kept += r.kept;
    sampled += r.sampled;
    failed += r.ok ? 0 : 1;
  }
  if (global.json) {
    nlohmann::json j;
    j["run"] = o.out.string();
    j["file"] = (o.out / storage::schema::kBlendsFile).string();
    j["source"] = in.source.name;
    j["target"] = in.target.name;
    j["correspondence"] = in.origin;
    j["seed"] = o.seed;
    j["paths"] = o.paths;
    j["paths_done"] = run.tasks_done;
    j["paths_before"] = run.tasks_before;
    j["paths_failed"] = failed;
    j["inbetweens_sampled"] = sampled;
    j["inbetweens_kept"] = kept;
    j["wall_seconds"] = run.wall_seconds;
    j["threads_per_rank"] = run.threads_per_rank;
    j["ranks"] = run.ranks;
    j["ranking"] = nlohmann::json::array();
    for (std::uint32_t p : selection.ranking)
      j["ranking"].push_back({{"path", p}, {"score", records[p].score}, {"kept", records[p].kept}});
    j["distinct"] = nlohmann::json::array();
    for (const auto& [p, i] : selection.distinct) j["distinct"].push_back({{"path", p}, {"index", i}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "blend {} -> {}: {} paths ({} this run, {} failed), {} of {} in-betweens kept, {:.2f} s on {} "
        "rank(s) x {} thread(s)\n",
        in.source.name, in.target.name, records.size(), run.tasks_done, failed, kept, sampled, run.wall_seconds, run.ranks,
        run.threads_per_rank);
    std::cout << "  best paths:";
    for (std::size_t r = 0; r < std::min<std::size_t>(5, selection.ranking.size()); ++r)
      std::cout << fmt::format(" {} ({:.3f}, {} kept)", selection.ranking[r], records[selection.ranking[r]].score,
                               records[selection.ranking[r]].kept);
    std::cout << "\n  distinct in-betweens (path, index):";
    for (const auto& [p, i] : selection.distinct) std::cout << fmt::format(" ({}, {})", p, i);
    std::cout << fmt::format("\n  run: {}\n", (o.out / storage::schema::kBlendsFile).string());
  }
  return failed > 0 ? kExitSomePathsFailed : kExitOk;
}

// ---- blend-at -------------------------------------------------------------------------------------

struct BlendAtOptions {
  fs::path source, target, out, correspondence;
  double t = 0.5;
  std::string parts;  ///< comma-separated source part names
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    if (end > begin) out.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

int blend_at_action(const BlendAtOptions& o, const GlobalOptions& global) {
  const std::string ext = o.out.extension().string();
  if (ext != ".xml" && ext != ".json")
    throw InvalidInput(o.out.string() + ": --out must end in .xml (TopoBlender graph) or .json (native graph)");
  const BlendInputs in = load_blend_inputs(o.source, o.target, o.correspondence);
  const auto plan = prepare_blend(in.source, in.target, in.correspondence);
  const std::vector<std::string> names = split_names(o.parts);
  InBetween ib;
  if (names.empty()) {
    ib = evaluate_inbetween(*plan, default_blend_order(*plan), o.t);
  } else {
    std::vector<PartId> parts;
    for (const std::string& name : names) {
      const auto it = std::find_if(in.source.parts.begin(), in.source.parts.end(), [&](const Part& p) { return p.name == name; });
      if (it == in.source.parts.end()) throw NotFound(fmt::format("--parts: shape {} has no part '{}'", in.source.name, name));
      parts.emplace_back(static_cast<std::size_t>(it - in.source.parts.begin()));
    }
    ib = blend_parts(*plan, parts, o.t);
  }
  ib.graph.name = fmt::format("{}-{}-t{}", in.source.name, in.target.name, o.t);
  storage::write_shape(ib.graph, o.out);
  storage::BlendProvenance provenance;
  provenance.source = fs::absolute(o.source);
  provenance.target = fs::absolute(o.target);
  provenance.correspondence =
      o.correspondence.empty() ? storage::kGeoTopoCorrespondence : fs::absolute(o.correspondence).string();
  provenance.t = o.t;
  provenance.parts = names;
  provenance.graph = fs::absolute(o.out);
  storage::write_blend_provenance(provenance);
  if (global.json) {
    nlohmann::json j = {{"graph", o.out.string()},
                        {"provenance", storage::blend_provenance_path(o.out).string()},
                        {"t", o.t},
                        {"parts", ib.graph.part_count()},
                        {"plausible", ib.scores.is_plausible()},
                        {"deviations",
                         {{"global_symmetry", ib.scores.global_symmetry},
                          {"group_symmetry", ib.scores.group_symmetry},
                          {"contact", ib.scores.contact}}}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{}: in-between of {} -> {} at t = {} ({} parts{}), {}\n", o.out.string(), in.source.name,
                             in.target.name, o.t, ib.graph.part_count(), names.empty() ? "" : ", part blending",
                             ib.scores.is_plausible() ? "plausible" : "rejected by a filter");
  }
  return kExitOk;
}

// ---- blend-show -----------------------------------------------------------------------------------

struct BlendShowOptions {
  fs::path run;
  std::vector<std::string> pair;       ///< SOURCE TARGET of a run of many pairs
  std::int64_t path = -1, index = -1;  ///< -1: not given
  fs::path out;
};

nlohmann::json inbetween_json(const storage::BlendInBetweenInfo& b) {
  return {{"path", b.path},
          {"index", b.index},
          {"t", b.t},
          {"distinct", b.distinct},
          {"score", b.scores.score()},
          {"deviations",
           {{"global_symmetry", b.scores.global_symmetry},
            {"group_symmetry", b.scores.group_symmetry},
            {"contact", b.scores.contact}}}};
}

int blend_show_action(const BlendShowOptions& o, const GlobalOptions& global) {
  const storage::BlendReader reader =
      o.pair.empty() ? storage::BlendReader::open(o.run) : storage::BlendReader::open(o.run, o.pair[0], o.pair[1]);
  if (o.index >= 0 && o.path < 0) throw InvalidInput("--index needs --path");
  const auto path = static_cast<std::uint32_t>(o.path), index = static_cast<std::uint32_t>(o.index);
  if (o.path >= 0 && o.index >= 0) {
    const storage::BlendInBetweenInfo info = reader.inbetween_info(path, index);
    const StructureGraph g = reader.read_inbetween(path, index);
    if (!o.out.empty()) storage::write_shape(g, o.out);
    if (global.json) {
      nlohmann::json j = inbetween_json(info);
      j["parts"] = g.part_count();
      if (!o.out.empty()) j["graph"] = o.out.string();
      std::cout << j.dump(2) << "\n";
    } else if (o.out.empty()) {
      std::cout << storage::format_native_graph(g);
    } else {
      std::cout << fmt::format("{}: path {} in-between {} (t = {:.4f}, {} parts)\n", o.out.string(), info.path, info.index,
                               info.t, g.part_count());
    }
    return kExitOk;
  }
  nlohmann::json j;
  std::string text = fmt::format("{} -> {}, seed {}, {} paths{}{}\n", reader.source_name(), reader.target_name(), reader.seed(),
                                 reader.paths().size(), reader.complete() ? "" : " (incomplete)",
                                 reader.pair_error().empty() ? "" : "; cannot be blended: " + reader.pair_error());
  j["source"] = reader.source_name();
  j["target"] = reader.target_name();
  j["seed"] = reader.seed();
  if (o.path >= 0) {
    j["inbetweens"] = nlohmann::json::array();
    for (const auto& b : reader.inbetweens(path)) {
      j["inbetweens"].push_back(inbetween_json(b));
      text +=
          fmt::format("  index {:3}  t {:.4f}  score {:.4f}  deviations {:.4f} {:.4f} {:.4f}{}\n", b.index, b.t, b.scores.score(),
                      b.scores.global_symmetry, b.scores.group_symmetry, b.scores.contact, b.distinct ? "  distinct" : "");
    }
  } else {
    j["paths"] = nlohmann::json::array();
    for (std::uint32_t p : reader.ranking()) {
      const storage::BlendPathInfo& info = reader.paths()[p];
      j["paths"].push_back(
          {{"path", p},
           {"rank", info.rank},
           {"seed", info.seed},
           {"score", info.score},
           {"kept", info.kept},
           {"sampled", info.sampled},
           {"rejected", {{"global", info.rejected_global}, {"group", info.rejected_group}, {"contact", info.rejected_contact}}}});
      text += fmt::format("  rank {:3}  path {:3}  score {:.4f}  kept {}/{}  rejected global {} group {} contact {}{}\n",
                          info.rank, p, info.score, info.kept, info.sampled, info.rejected_global, info.rejected_group,
                          info.rejected_contact, info.ok ? "" : "  failed: " + info.error);
    }
    j["distinct"] = nlohmann::json::array();
    for (const auto& b : reader.distinct()) j["distinct"].push_back(inbetween_json(b));
  }
  std::cout << (global.json ? j.dump(2) + "\n" : text);
  return kExitOk;
}

}  // namespace

void add_blend_commands(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BlendCommandOptions>();
  CLI::App* cmd = app.add_subcommand("blend", "Blend two shapes: N paths x B in-betweens, filtered, ranked, k distinct marked");
  cmd->add_option("source", o->source, "Source shape (.xml or .json)")->required();
  cmd->add_option("target", o->target, "Target shape (.xml or .json)")->required();
  cmd->add_option("--out", o->out, "Blend run folder (created; blends.h5 inside, README \"Blending\")")->required();
  cmd->add_option("--correspondence", o->correspondence,
                  "correspondence.txt (the authors') or .json (ours); default: GeoTopo's correspond()");
  add_blend_run_options(*cmd, *o, false);
  cmd->footer(
      examples({"topomorph blend a.json b.json --paths 20 --inbetweens 20 --seed 1 --out ab.blend",
                "topomorph blend SimpleChair1.xml shortChair01.xml --correspondence correspondence.txt --out chairs.blend",
                "topomorph blend a.json b.json --out ab.blend --resume   # after a crash or Ctrl-C (exit 75)"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return blend_action(*o, global); }; });

  auto a = std::make_shared<BlendAtOptions>();
  CLI::App* at = app.add_subcommand("blend-at", "The in-between of two shapes at time t (default schedule, or part blending)");
  at->add_option("source", a->source, "Source shape (.xml or .json)")->required();
  at->add_option("target", a->target, "Target shape (.xml or .json)")->required();
  at->add_option("--t", a->t, "Global time in [0, 1] (0 = source, 1 = target)")->check(CLI::Range(0.0, 1.0));
  at->add_option("--out", a->out, "Graph file: .xml (TopoBlender) or .json (native); FILE.blend.json records how")->required();
  at->add_option("--parts", a->parts, "Part blending: source part names, comma-separated (with their symmetry partners)");
  at->add_option("--correspondence", a->correspondence, "correspondence.txt or .json; default: GeoTopo's correspond()");
  at->footer(examples({"topomorph blend-at a.json b.json --t 0.5 --out mid.json",
                       "topomorph blend-at SimpleChair1.xml shortChair01.xml --t 0.3 --parts back --out back.xml"}));
  at->callback([a, &global, &action] { action = [a, &global] { return blend_at_action(*a, global); }; });

  auto s = std::make_shared<BlendShowOptions>();
  CLI::App* show =
      app.add_subcommand("blend-show", "List a blend run's ranked paths, a path's in-betweens, or write one in-between");
  show->add_option("run", s->run, "Blend run folder (topomorph blend --out, or RESULTS/blends/RUN of topomorph blends)")
      ->required();
  show->add_option("--pair", s->pair, "The pair SOURCE TARGET (needed when the run holds several)")->expected(2);
  show->add_option("--path", s->path, "Path index P: list its kept in-betweens")->check(CLI::NonNegativeNumber);
  show->add_option("--index", s->index, "In-between index I of path P: print (or --out) its graph")
      ->check(CLI::NonNegativeNumber);
  show->add_option("--out", s->out, "Write the in-between graph (.xml or .json)");
  show->footer(examples({"topomorph blend-show ab.blend", "topomorph blend-show ab.blend --path 3",
                         "topomorph blend-show ab.blend --path 3 --index 7 --out ib.json"}));
  show->callback([s, &global, &action] { action = [s, &global] { return blend_show_action(*s, global); }; });
}

}  // namespace topomorph::engine
