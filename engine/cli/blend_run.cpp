// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the shared parts of `blend` and `blends`.
#include "engine/cli/blend_run.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/blend/select_distinct.h"
#include "scheduler/progress.h"
#include "storage/blend_graph_codec.h"
#include "storage/native_graph.h"

namespace topomorph::engine {

void add_blend_run_options(CLI::App& cmd, BlendRunOptions& o, bool many_pairs) {
  const std::string per_pair = many_pairs ? " per pair" : "";
  cmd.add_option("--paths", o.paths, "Paths N" + per_pair + " (0 default schedule, 1 reversed, the rest seeded random orders)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  cmd.add_option("--inbetweens", o.inbetweens, "In-betweens b* sampled per path")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 16));
  cmd.add_option("-k,--distinct", o.distinct, "Distinct in-betweens k marked" + per_pair + " (k-medoids over its kept ones)");
  cmd.add_option("--seed", o.seed,
                 many_pairs ? "Run seed; path p of pair q is sampled with task_seed(seed, q * N + p)"
                            : "Run seed; path p is sampled with task_seed(seed, p)");
  cmd.add_option("--threads", o.threads, "oneTBB threads per process (0 = every core this process may use)");
  cmd.add_flag("--resume", o.resume, "Continue an interrupted run (committed paths are skipped)");
  cmd.add_option("--batch-paths", o.batch_paths, "Paths per committed batch (at most)")->check(CLI::PositiveNumber);
  cmd.add_option("--batch-seconds", o.batch_seconds, "Commit a non-empty batch at least this often");
}

workers::BlendParameters blend_parameters(const BlendRunOptions& o) {
  workers::BlendParameters parameters;
  parameters.seed = o.seed;
  parameters.options.paths = o.paths;
  parameters.options.inbetweens = o.inbetweens;
  parameters.options.distinct = o.distinct;
  return parameters;
}

scheduler::RunSummary run_blend_tasks(const scheduler::MpiSession& session, const scheduler::ShardPlan& plan,
                                      storage::BlendStore* store,
                                      const std::function<const workers::PreparedBlendPair&(std::uint64_t pair)>& pair_at,
                                      const workers::BlendParameters& parameters, const BlendRunOptions& o,
                                      const GlobalOptions& global) {
  const scheduler::TaskFunction task = [&](std::uint64_t k) {
    const workers::BlendTask t = workers::blend_task_at(TaskId(k), o.paths);
    const workers::BlendPathRecord r = workers::run_blend_task(t, pair_at(t.pair), parameters);
    const storage::BlendRecord record =
        r.ok ? storage::make_blend_record(t.pair, r.path) : storage::failed_blend_record(t.pair, t.path, r.seed, r.error);
    return scheduler::TaskOutcome{k, r.ok, r.error, storage::encode_blend_record(record), r.seconds};
  };
  const scheduler::CommitSink sink = [store](std::vector<scheduler::TaskOutcome>&& batch) {
    std::vector<storage::TaskRecord> records;
    for (auto& outcome : batch) records.push_back({outcome.task, std::move(outcome.record), outcome.seconds});
    store->commit(std::move(records));
  };
  scheduler::DispatchOptions options;
  options.threads = o.threads;
  options.commit_tasks = o.batch_paths;
  options.commit_seconds = o.batch_seconds;
  options.progress = {
      .is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = global.log_level == "off", .unit = "paths"};
  const bool master = session.is_master();
  return scheduler::run_tasks(session, plan, master ? store->committed_count() : 0, task, master ? sink : scheduler::CommitSink{},
                              options);
}

storage::BlendManifest make_blend_run_manifest(const BlendPlanOptions& p, std::uint64_t seed, std::size_t paths,
                                               std::size_t inbetweens, std::size_t distinct) {
  storage::BlendManifest m;
  m.seed = seed;
  m.paths = static_cast<std::uint32_t>(paths);
  m.inbetweens = static_cast<std::uint32_t>(inbetweens);
  m.distinct = static_cast<std::uint32_t>(distinct);
  const PlausibilityThresholds& th = p.thresholds;
  m.parameters = fmt::format(
      "blend.filter=1\nplan.align_turns={}\nplan.relink_max_scale={}\nplan.relink_min_parameter_gap={}\n"
      "plan.relink_min_scale={}\nplan.relink_sweeps={}\nthresholds.contact={}\nthresholds.global_symmetry={}\n"
      "thresholds.group_symmetry={}\nthresholds.symmetric_input={}\n",
      p.align_turns ? 1 : 0, p.relink_max_scale, p.relink_min_parameter_gap, p.relink_min_scale, p.relink_sweeps, th.contact,
      th.global_symmetry, th.group_symmetry, th.symmetric_input);
  m.tool_version = TOPOMORPH_VERSION;
  return m;
}

storage::BlendPairManifest make_blend_pair_manifest(storage::BlendManifest& m, const StructureGraph& source,
                                                    const std::string& source_path, const StructureGraph& target,
                                                    const std::string& target_path, const Correspondence& c,
                                                    const std::string& origin, const BlendPlan* plan, std::string error) {
  storage::BlendPairManifest p;
  p.source = m.add_shape(source.name, source_path, storage::format_native_graph(source));
  p.target = m.add_shape(target.name, target_path, storage::format_native_graph(target));
  p.correspondence_origin = origin;
  p.correspondence_json = storage::format_blend_correspondence(c, source, target);
  p.error = std::move(error);
  if (plan != nullptr) {
    for (const AugmentedNode& n : plan->graph().nodes) p.nodes.push_back(n.name);
    for (const BlendOp& op : plan->ops()) {
      storage::BlendManifestOp mo{to_string(op.kind), {}};
      for (BlendNodeId n : op.nodes) mo.nodes.push_back(n.value);
      p.ops.push_back(std::move(mo));
    }
  }
  return p;
}

storage::BlendSelection select_from_records(const std::vector<storage::BlendRecord>& records, std::size_t k) {
  std::vector<BlendPath> paths;
  for (const storage::BlendRecord& r : records) {
    BlendPath p;
    p.index = r.path;
    p.kept = r.ok ? r.kept : 0;
    p.score = r.ok ? r.score : -1.0;  // failed paths rank last
    for (const storage::BlendInBetweenRecord& b : r.inbetweens) {
      InBetween ib;
      ib.path = r.path;
      ib.index = b.index;
      ib.t = b.t;
      ib.scores = b.scores;
      ib.descriptor = b.descriptor;
      if (!ib.descriptor) ib.graph = storage::decode_blend_graph(b.graph, "in-between");
      p.inbetweens.push_back(std::move(ib));
    }
    paths.push_back(std::move(p));
  }
  storage::BlendSelection s;
  for (std::size_t position : rank_paths(paths)) s.ranking.push_back(static_cast<std::uint32_t>(paths[position].index));
  for (const InBetweenRef& ref : select_distinct_inbetweens(paths, k))
    s.distinct.emplace_back(static_cast<std::uint32_t>(paths[ref.path].index),
                            static_cast<std::uint32_t>(paths[ref.path].inbetweens[ref.index].index));
  std::sort(s.distinct.begin(), s.distinct.end());
  return s;
}

}  // namespace topomorph::engine
