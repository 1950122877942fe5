// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the read-only view of a blend run that is still writing (design in blend_run_progress.h).
#include "storage/blend_run_progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <system_error>

#include "core/common/errors.h"
#include "storage/batch_file.h"
#include "storage/batch_log.h"
#include "storage/blend_graph_codec.h"
#include "storage/durable_file.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kNoRank = 0xffffffffu;

BlendPathInfo not_computed(std::uint32_t path) {
  BlendPathInfo info;
  info.path = path;
  info.ok = false;
  info.error = "not computed";
  info.rank = kNoRank;
  return info;
}

BlendPathInfo info_of(const BlendRecord& r) {
  BlendPathInfo info;
  info.path = r.path;
  info.seed = r.seed;
  info.ok = r.ok;
  info.error = r.error;
  info.score = r.score;
  info.rank = kNoRank;
  info.sampled = r.sampled;
  info.kept = r.kept;
  info.rejected_global = r.rejected_global;
  info.rejected_group = r.rejected_group;
  info.rejected_contact = r.rejected_contact;
  info.order = r.order;
  return info;
}

/// The path facts of a committed path as a record without in-betweens (what the selector ranks by).
BlendRecord record_of(std::uint32_t pair, const BlendPathInfo& info) {
  BlendRecord r;
  r.pair = pair;
  r.path = info.path;
  r.seed = info.seed;
  r.ok = info.ok;
  r.error = info.error;
  r.order = info.order;
  r.sampled = info.sampled;
  r.kept = info.kept;
  r.rejected_global = info.rejected_global;
  r.rejected_group = info.rejected_group;
  r.rejected_contact = info.rejected_contact;
  r.score = info.score;
  return r;
}

BlendInBetweenInfo inbetween_of(std::uint32_t path, const BlendInBetweenRecord& b) {
  BlendInBetweenInfo info;
  info.path = path;
  info.index = b.index;
  info.t = b.t;
  info.scores = b.scores;
  info.distinct = false;
  info.local_t = b.local_t;
  return info;
}

}  // namespace

BlendPairProgress::BlendPairProgress(fs::path dir, std::shared_ptr<const std::vector<std::string>> batches, std::uint32_t pair,
                                     std::string source, std::string target, std::string pair_error,
                                     std::uint32_t inbetweens_per_path, std::vector<std::string> node_names,
                                     std::vector<BlendPathInfo> paths, std::vector<std::uint32_t> ranking,
                                     std::vector<std::optional<RecordRef>> refs, std::vector<BlendPathKept> kept)
    : dir_(std::move(dir)),
      batches_(std::move(batches)),
      pair_(pair),
      source_(std::move(source)),
      target_(std::move(target)),
      pair_error_(std::move(pair_error)),
      inbetweens_per_path_(inbetweens_per_path),
      node_names_(std::move(node_names)),
      paths_(std::move(paths)),
      ranking_(std::move(ranking)),
      refs_(std::move(refs)),
      kept_(std::move(kept)) {}

const BlendPathKept& BlendPairProgress::kept(std::uint32_t path) const {
  if (path >= paths_.size())
    throw NotFound(fmt::format("{}: pair {} -> {} has no path {} (its paths are 0 to {})", dir_.string(), source_, target_, path,
                               paths_.size() - 1));
  return kept_[path];
}

BlendRecord BlendPairProgress::record(std::uint32_t path) const {
  if (path >= paths_.size())
    throw NotFound(fmt::format("{}: pair {} -> {} has no path {} (its paths are 0 to {})", dir_.string(), source_, target_, path,
                               paths_.size() - 1));
  if (!refs_[path])
    throw NotFound(fmt::format("{}: pair {} -> {}, path {} is not committed yet ({} of {} paths committed)", dir_.string(),
                               source_, target_, path, committed(), paths_.size()));
  const RecordRef ref = *refs_[path];
  const fs::path file = batch_path(dir_, batches_->at(ref.batch));
  const BatchReader batch = BatchReader::open(file);
  if (ref.record >= batch.size())
    throw StoreError(
        fmt::format("{}: holds {} records, the journal's index names record {}", file.string(), batch.size(), ref.record));
  BlendRecord r = decode_blend_record(batch.record(ref.record), fmt::format("{} record {}", file.string(), ref.record));
  if (r.pair != pair_ || r.path != path)
    throw StoreError(fmt::format("{}: record {} is pair {} path {}, not pair {} path {}", file.string(), ref.record, r.pair,
                                 r.path, pair_, path));
  return r;
}

std::vector<BlendInBetweenInfo> BlendPairProgress::inbetweens(std::uint32_t path) const {
  if (path >= paths_.size())
    throw NotFound(fmt::format("{}: pair {} -> {} has no path {} (its paths are 0 to {})", dir_.string(), source_, target_, path,
                               paths_.size() - 1));
  std::vector<BlendInBetweenInfo> out;
  if (!refs_[path]) return out;
  for (const BlendInBetweenRecord& b : record(path).inbetweens) out.push_back(inbetween_of(path, b));
  return out;
}

const BlendInBetweenRecord& BlendPairProgress::find_kept(const BlendRecord& r, std::uint32_t index) const {
  std::string kept;
  for (const BlendInBetweenRecord& b : r.inbetweens) {
    if (b.index == index) return b;
    kept += (kept.empty() ? "" : ", ") + std::to_string(b.index);
  }
  throw NotFound(fmt::format("{}: pair {} -> {}, path {} has no in-between {} ({} of {} kept{}{})", dir_.string(), source_,
                             target_, r.path, index, r.inbetweens.size(), inbetweens_per_path_, kept.empty() ? "" : ": ", kept));
}

BlendInBetweenInfo BlendPairProgress::inbetween_info(std::uint32_t path, std::uint32_t index) const {
  const BlendRecord r = record(path);
  return inbetween_of(path, find_kept(r, index));
}

StructureGraph BlendPairProgress::read_inbetween(std::uint32_t path, std::uint32_t index) const {
  const BlendRecord r = record(path);
  return decode_blend_graph(find_kept(r, index).graph, fmt::format("{} path {} in-between {}", dir_.string(), path, index));
}

std::unique_ptr<BlendRunProgress> BlendRunProgress::open(const fs::path& dir, BlendSelector select) {
  std::unique_ptr<BlendRunProgress> view(new BlendRunProgress());
  view->dir_ = dir;
  view->manifest_ = read_blend_manifest(dir);
  view->fingerprint_ = view->manifest_.fingerprint();
  view->select_ = std::move(select);
  view->refresh();
  return view;
}

bool BlendRunProgress::refresh() {
  const fs::path jpath = dir_ / schema::kJournalFile;
  const std::uint32_t n = manifest_.paths;
  const auto pair_count = static_cast<std::uint32_t>(manifest_.pairs.size());
  std::uintmax_t from = 0;
  bool published = false;
  std::uint64_t committed = 0;
  std::shared_ptr<const std::vector<std::string>> old_batches;
  std::vector<std::shared_ptr<const BlendPairProgress>> old_pairs;
  {
    std::lock_guard lock(mutex_);
    from = journal_bytes_;
    published = published_;
    committed = committed_;
    old_batches = batches_;
    old_pairs = pairs_;
  }
  // A journal shorter than what was taken in was rewritten by a resume that set lost batches
  // aside: start over from its first line.
  std::error_code ec;
  const bool shrunk = from > 0 && fs::file_size(jpath, ec) < from;
  const bool restart = shrunk || old_pairs.empty();
  if (restart) {
    from = 0;
    published = false;
    committed = 0;
    old_batches.reset();
    old_pairs.clear();
  }
  const Journal fresh = read_journal(jpath, from);
  if (fresh.entries.empty() && !restart) return false;

  auto names = std::make_shared<std::vector<std::string>>(old_batches ? *old_batches : std::vector<std::string>{});
  struct Work {
    std::vector<BlendPathInfo> paths;
    std::vector<std::optional<BlendPairProgress::RecordRef>> refs;
    std::vector<BlendPathKept> kept;
  };
  std::map<std::uint32_t, Work> touched;
  const auto work_of = [&](std::uint32_t q) -> Work& {
    auto it = touched.find(q);
    if (it != touched.end()) return it->second;
    Work w;
    if (!old_pairs.empty()) {
      w.paths = old_pairs[q]->paths();
      w.refs = old_pairs[q]->refs();
      for (std::uint32_t p = 0; p < n; ++p) w.kept.push_back(old_pairs[q]->kept(p));
    } else {
      for (std::uint32_t p = 0; p < n; ++p) w.paths.push_back(not_computed(p));
      w.refs.assign(n, std::nullopt);
      w.kept.assign(n, BlendPathKept{});
    }
    return touched.emplace(q, std::move(w)).first->second;
  };
  if (restart)
    for (std::uint32_t q = 0; q < pair_count; ++q) (void)work_of(q);

  for (const JournalEntry& e : fresh.entries) {
    if (e.kind == JournalEntry::Kind::Publish) {
      if (e.file == schema::kBlendsFile) published = true;
      continue;
    }
    const fs::path path = batch_path(dir_, e.file);
    if (!fs::exists(path, ec)) throw StoreError(path.string() + ": journaled but missing");
    if (file_hash(path) != e.hash) throw StoreError(path.string() + ": content differs from the journal's hash (damaged)");
    const BatchContents batch = read_batch_file(path);
    if (batch.header.run_kind != schema::kRunBlend || batch.header.fingerprint != fingerprint_)
      throw StoreError(fmt::format("{}: a batch of run {} {}, not of this blend run ({})", path.string(), batch.header.run_kind,
                                   batch.header.fingerprint, fingerprint_));
    if (batch.size() != e.count)
      throw StoreError(fmt::format("{}: holds {} records, its journal line says {}", path.string(), batch.size(), e.count));
    const auto b = static_cast<std::uint32_t>(names->size());
    names->push_back(e.file);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const std::uint64_t task = batch.tasks[i];
      if (task >= manifest_.task_total())
        throw StoreError(fmt::format("{}: task {} outside the run's {} tasks", path.string(), task, manifest_.task_total()));
      const BlendRecord r = decode_blend_record(batch.record(i), fmt::format("{} record {}", path.string(), i));
      if (static_cast<std::uint64_t>(r.pair) * n + r.path != task || r.path >= n)
        throw StoreError(fmt::format("{}: record of task {} is pair {} path {}", path.string(), task, r.pair, r.path));
      Work& w = work_of(r.pair);
      if (w.refs[r.path]) throw StoreError(fmt::format("{}: pair {} path {} committed twice", path.string(), r.pair, r.path));
      w.paths[r.path] = info_of(r);
      w.refs[r.path] = BlendPairProgress::RecordRef{b, static_cast<std::uint32_t>(i)};
      BlendPathKept& k = w.kept[r.path];
      k.count = static_cast<std::uint32_t>(r.inbetweens.size());
      for (const BlendInBetweenRecord& ib : r.inbetweens) {
        k.global_symmetry = std::max(k.global_symmetry, ib.scores.global_symmetry);
        k.group_symmetry = std::max(k.group_symmetry, ib.scores.group_symmetry);
        k.contact = std::max(k.contact, ib.scores.contact);
      }
      ++committed;
    }
  }

  // Rank the touched pairs' committed paths with the selector consolidation uses.
  std::vector<std::shared_ptr<const BlendPairProgress>> next = old_pairs;
  next.resize(pair_count);
  for (auto& [q, w] : touched) {
    std::vector<BlendRecord> records;
    for (std::uint32_t p = 0; p < n; ++p)
      if (w.refs[p]) records.push_back(record_of(q, w.paths[p]));
    std::vector<std::uint32_t> ranking;
    if (!records.empty()) {
      ranking = select_(q, records).ranking;
      std::vector<bool> seen(n, false);
      for (std::uint32_t p : ranking)
        if (p >= n || !w.refs[p] || seen[p])
          throw StoreError(fmt::format("{}: pair {}: the ranking names path {} twice or not committed", dir_.string(), q, p));
        else
          seen[p] = true;
      if (ranking.size() != records.size())
        throw StoreError(fmt::format("{}: pair {}: the ranking holds {} of its {} committed paths", dir_.string(), q,
                                     ranking.size(), records.size()));
    }
    for (std::size_t k = 0; k < ranking.size(); ++k) w.paths[ranking[k]].rank = static_cast<std::uint32_t>(k);
    const BlendPairManifest& pm = manifest_.pairs[q];
    next[q] = std::make_shared<const BlendPairProgress>(dir_, names, q, manifest_.source_name(q), manifest_.target_name(q),
                                                        pm.error, manifest_.inbetweens, pm.nodes, std::move(w.paths),
                                                        std::move(ranking), std::move(w.refs), std::move(w.kept));
  }
  // Untouched pairs keep their snapshot; it names batches by index into the old list, which is a
  // prefix of the new one.
  std::lock_guard lock(mutex_);
  journal_bytes_ = fresh.whole_bytes;
  published_ = published;
  committed_ = committed;
  batches_ = std::move(names);
  pairs_ = std::move(next);
  return true;
}

std::uint64_t BlendRunProgress::committed_count() const {
  std::lock_guard lock(mutex_);
  return committed_;
}

bool BlendRunProgress::published() const {
  std::lock_guard lock(mutex_);
  return published_;
}

std::optional<std::uint32_t> BlendRunProgress::find_pair(const std::string& source, const std::string& target) const {
  for (std::uint32_t q = 0; q < manifest_.pairs.size(); ++q)
    if (manifest_.source_name(q) == source && manifest_.target_name(q) == target) return q;
  return std::nullopt;
}

std::shared_ptr<const BlendPairProgress> BlendRunProgress::pair(std::uint32_t pair) const {
  std::lock_guard lock(mutex_);
  if (pair >= pairs_.size())
    throw NotFound(fmt::format("blend run {}: no pair {} (it has {})", dir_.string(), pair, pairs_.size()));
  return pairs_[pair];
}

std::vector<BlendPairSummary> BlendRunProgress::pairs() const {
  std::vector<std::shared_ptr<const BlendPairProgress>> snapshot;
  {
    std::lock_guard lock(mutex_);
    snapshot = pairs_;
  }
  std::vector<BlendPairSummary> out;
  for (const auto& p : snapshot) {
    BlendPairSummary s;
    s.pair = p->pair_index();
    s.source = p->source_name();
    s.target = p->target_name();
    s.paths = static_cast<std::uint32_t>(p->paths().size());
    s.committed = p->committed();
    for (const BlendPathInfo& info : p->paths())
      if (p->is_committed(info.path)) {
        if (!info.ok) ++s.failed;
        s.kept += info.kept;
      }
    s.error = p->pair_error();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace topomorph::storage
