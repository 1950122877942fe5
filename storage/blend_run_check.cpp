// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: blend runs of a result store, listed and verified.
#include "storage/blend_run_check.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/common/errors.h"
#include "storage/batch_file.h"
#include "storage/batch_log.h"
#include "storage/blend_record.h"
#include "storage/blend_store.h"
#include "storage/durable_file.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

std::vector<fs::path> blend_run_dirs(const fs::path& results) {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path root = results / schema::kBlendRunsDir;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory(ec) && fs::exists(e.path() / schema::kManifestFile, ec)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

BlendRunInfo read_blend_run_info(const fs::path& dir) {
  const BlendManifest m = read_blend_manifest(dir);
  const Journal journal = read_journal(dir / schema::kJournalFile);
  BlendRunInfo info;
  info.name = dir.filename().string();
  info.dir = dir;
  info.pair_count = m.pairs.size();
  info.paths_per_pair = m.paths;
  info.inbetweens_per_path = m.inbetweens;
  info.seed = m.seed;
  info.task_total = m.task_total();
  for (const JournalEntry& e : journal.entries)
    if (e.kind == JournalEntry::Kind::Commit) {
      info.committed += e.count;
      ++info.batches;
    }
  try {
    info.pairs = list_blend_pairs(dir);
    info.has_blends = true;
    std::uint64_t committed = 0;
    for (const BlendPairSummary& p : info.pairs) {
      committed += p.committed;
      info.kept_inbetweens += p.kept;
    }
    info.complete = committed == info.task_total;
    std::error_code ec;
    info.blends_bytes = fs::file_size(dir / schema::kBlendsFile, ec);
    if (committed != info.committed)
      info.problem = fmt::format("{} holds {} paths, the journal {} (stale: rerun with --resume to consolidate)",
                                 schema::kBlendsFile, committed, info.committed);
  } catch (const Error& e) {
    info.problem = e.what();
  }
  return info;
}

BlendRunCheck check_blend_run(const fs::path& dir) {
  BlendRunCheck check;
  const std::string who = "blend run " + dir.filename().string() + ": ";
  const auto problem = [&](const std::string& p) { check.problems.push_back(who + p); };
  BlendManifest m;
  Journal journal;
  try {
    m = read_blend_manifest(dir);
    journal = read_journal(dir / schema::kJournalFile);
  } catch (const Error& e) {
    problem(e.what());
    return check;
  }
  const std::uint64_t total = m.task_total();
  std::vector<bool> seen(total, false);
  std::uint64_t committed = 0;
  const std::string fingerprint = m.fingerprint();
  for (const JournalEntry& e : journal.entries) {
    if (e.kind != JournalEntry::Kind::Commit) continue;
    ++check.batches_checked;
    const fs::path file = batch_path(dir, e.file);
    try {
      if (file_hash(file) != e.hash) {
        problem(e.file + ": differs from its journaled hash (--resume recomputes its paths)");
        continue;
      }
      const BatchContents batch = read_batch_file(file);
      if (batch.header.run_kind != schema::kRunBlend || batch.header.fingerprint != fingerprint)
        problem(e.file + ": belongs to another run");
      if (batch.size() != e.count) problem(fmt::format("{}: {} records, the journal says {}", e.file, batch.size(), e.count));
      for (std::size_t i = 0; i < batch.size(); ++i) {
        const std::uint64_t task = batch.tasks[i];
        if (task >= total) {
          problem(fmt::format("{}: task {} out of range ({} tasks)", e.file, task, total));
          continue;
        }
        if (seen[task]) problem(fmt::format("{}: task {} committed twice", e.file, task));
        seen[task] = true;
        ++committed;
        const BlendRecord r = decode_blend_record(batch.record(i));
        if (static_cast<std::uint64_t>(r.pair) * m.paths + r.path != task)
          problem(fmt::format("{}: record of task {} is pair {} path {}", e.file, task, r.pair, r.path));
        else if (!r.ok && r.error.empty())
          problem(fmt::format("{}: failed path {} of pair {} without a message", e.file, r.path, r.pair));
        else if (r.ok && r.kept != r.inbetweens.size())
          problem(fmt::format("{}: pair {} path {} keeps {} in-betweens but records {}", e.file, r.pair, r.path, r.kept,
                              r.inbetweens.size()));
        ++check.paths_checked;
      }
    } catch (const Error& ex) {
      problem(e.file + ": " + ex.what());
    }
  }
  std::error_code ec;
  if (fs::exists(dir / schema::kBlendsFile, ec)) {
    try {
      const std::vector<BlendPairSummary> pairs = list_blend_pairs(dir);  // verifies the publish hash first
      if (pairs.size() != m.pairs.size())
        problem(fmt::format("blends.h5 holds {} pairs, the manifest {}", pairs.size(), m.pairs.size()));
      std::uint64_t in_file = 0;
      for (std::size_t q = 0; q < std::min(pairs.size(), m.pairs.size()); ++q) {
        in_file += pairs[q].committed;
        if (pairs[q].source != m.source_name(q) || pairs[q].target != m.target_name(q))
          problem(fmt::format("blends.h5 pair {} is {} -> {}, the manifest's {} -> {}", q, pairs[q].source, pairs[q].target,
                              m.source_name(q), m.target_name(q)));
      }
      if (in_file > committed) problem(fmt::format("blends.h5 holds {} paths, more than the {} committed", in_file, committed));
    } catch (const Error& e) {
      problem(e.what());
    }
  }
  return check;
}

}  // namespace topomorph::storage
