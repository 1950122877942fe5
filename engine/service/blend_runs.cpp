// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend runs of a served RESULTS folder (design in blend_runs.h).
#include "engine/service/blend_runs.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <system_error>

#include "core/common/errors.h"
#include "engine/cli/blend_run.h"
#include "storage/result_schema.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

// The only two places the service reads a blend run: the view of one of its pairs, and the listing
// of all of them that ListRuns shows.
storage::BlendReader open_run_pair(const fs::path& dir, const std::string& source, const std::string& target) {
  return storage::BlendReader::open(dir, source, target);
}

namespace {

BlendRunSummary summarize_run(const std::string& name, const fs::path& dir) {
  BlendRunSummary s;
  s.run = name;
  for (const storage::BlendPairSummary& pair : storage::list_blend_pairs(dir)) {
    ++s.pairs;
    s.paths_total += pair.paths;
    s.paths_committed += pair.committed;
  }
  s.complete = s.paths_committed == s.paths_total;
  return s;
}

/// size@mtime of DIR/blends.h5, or empty when it is absent.
std::string stamp_of(const fs::path& dir) {
  const fs::path file = dir / storage::schema::kBlendsFile;
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec) return {};
  const auto time = fs::last_write_time(file, ec);
  if (ec) return {};
  return std::to_string(size) + "@" + std::to_string(time.time_since_epoch().count());
}

}  // namespace

const std::vector<storage::BlendPathInfo>& BlendRunPair::paths() const { return reader_ ? reader_->paths() : progress_->paths(); }

const std::vector<std::uint32_t>& BlendRunPair::ranking() const { return reader_ ? reader_->ranking() : progress_->ranking(); }

const std::vector<std::string>& BlendRunPair::node_names() const {
  return reader_ ? reader_->node_names() : progress_->node_names();
}

std::vector<storage::BlendInBetweenInfo> BlendRunPair::inbetweens(std::uint32_t path) const {
  if (!reader_) return progress_->inbetweens(path);
  std::lock_guard lock(mutex_);
  return reader_->inbetweens(path);
}

storage::BlendPathKept BlendRunPair::kept(std::uint32_t path) const {
  if (!reader_) return progress_->kept(path);
  storage::BlendPathKept k;
  std::lock_guard lock(mutex_);
  const std::vector<storage::BlendInBetweenInfo> kept = reader_->inbetweens(path);
  k.count = static_cast<std::uint32_t>(kept.size());
  for (const storage::BlendInBetweenInfo& ib : kept) {
    k.global_symmetry = std::max(k.global_symmetry, ib.scores.global_symmetry);
    k.group_symmetry = std::max(k.group_symmetry, ib.scores.group_symmetry);
    k.contact = std::max(k.contact, ib.scores.contact);
  }
  return k;
}

storage::BlendInBetweenInfo BlendRunPair::inbetween_info(std::uint32_t path, std::uint32_t index) const {
  if (!reader_) return progress_->inbetween_info(path, index);
  std::lock_guard lock(mutex_);
  return reader_->inbetween_info(path, index);
}

StructureGraph BlendRunPair::read_inbetween(std::uint32_t path, std::uint32_t index) const {
  if (!reader_) return progress_->read_inbetween(path, index);
  std::lock_guard lock(mutex_);
  return reader_->read_inbetween(path, index);
}

BlendRuns::BlendRuns(fs::path blends_dir) : dir_(std::move(blends_dir)) { rescan(); }

void BlendRuns::rescan() {
  std::vector<Run> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec)) continue;
    Run r{it->path().filename().string(), it->path(), stamp_of(it->path()), nullptr};
    if (!r.stamp.empty() || fs::exists(r.dir / storage::schema::kManifestFile, ec)) found.push_back(std::move(r));
  }
  std::sort(found.begin(), found.end(), [](const Run& x, const Run& y) { return x.name < y.name; });
  std::map<std::string, BlendRunSummary> fresh;
  std::vector<Run> before;
  {
    std::lock_guard lock(mutex_);
    before = runs_;
    for (const Run& r : found) {
      const auto old = std::find_if(runs_.begin(), runs_.end(), [&](const Run& o) { return o.name == r.name; });
      if (!r.stamp.empty() && old != runs_.end() && old->stamp == r.stamp && summaries_.count(r.name) != 0)
        fresh.emplace(r.name, summaries_.at(r.name));
    }
  }
  // New or republished runs are read outside the lock (a full hash check of blends.h5), and so are
  // the new batches of runs still writing.
  std::vector<Run> served;
  for (Run& r : found) {
    if (!r.stamp.empty() && fresh.count(r.name) == 0) {
      try {
        fresh.emplace(r.name, summarize_run(r.name, r.dir));
        spdlog::info("blend run {}: {} pair(s), {} path(s)", r.name, fresh.at(r.name).pairs, fresh.at(r.name).paths_committed);
      } catch (const std::exception& e) {
        // Published but not servable (renamed, its publish line not journaled yet; or damaged):
        // served from its committed batches meanwhile.
        warn_once(r.name,
                  fmt::format("blend run {}: blends.h5 not served ({}); serving its committed batches", r.name, e.what()));
        r.stamp.clear();
      }
    }
    if (r.stamp.empty()) {
      const auto old = std::find_if(before.begin(), before.end(), [&](const Run& o) { return o.name == r.name; });
      if (old != before.end() && old->progress) {
        r.progress = old->progress;
        try {
          if (r.progress->refresh())
            spdlog::info("blend run {} (writing): {} of {} path(s) committed", r.name, r.progress->committed_count(),
                         r.progress->task_total());
        } catch (const std::exception& e) {
          warn_once(r.name, fmt::format("blend run {}: refresh failed (still serving the previous state): {}", r.name, e.what()));
        }
      } else {
        try {
          r.progress = storage::BlendRunProgress::open(
              r.dir,
              [](std::uint32_t, const std::vector<storage::BlendRecord>& records) { return select_from_records(records, 0); });
          spdlog::info("blend run {} (writing): {} of {} path(s) committed", r.name, r.progress->committed_count(),
                       r.progress->task_total());
        } catch (const std::exception& e) {
          warn_once(r.name, fmt::format("blend run {} not served: {}", r.name, e.what()));
          continue;
        }
      }
      BlendRunSummary s;
      s.run = r.name;
      s.pairs = r.progress->manifest().pairs.size();
      s.paths_total = r.progress->task_total();
      s.paths_committed = r.progress->committed_count();
      s.complete = false;
      fresh[r.name] = s;
    }
    served.push_back(r);
  }
  std::lock_guard lock(mutex_);
  for (auto it = opened_.begin(); it != opened_.end();) {
    const std::string& run = std::get<0>(it->first);
    const auto now = std::find_if(served.begin(), served.end(), [&](const Run& r) { return r.name == run; });
    const auto old = std::find_if(runs_.begin(), runs_.end(), [&](const Run& r) { return r.name == run; });
    const bool keep = now != served.end() && old != runs_.end() && !now->stamp.empty() && now->stamp == old->stamp;
    it = keep ? std::next(it) : opened_.erase(it);
  }
  runs_ = std::move(served);
  summaries_ = std::move(fresh);
}

void BlendRuns::warn_once(const std::string& run, const std::string& message) {
  std::lock_guard lock(mutex_);
  auto& last = warned_[run];
  if (last == message) return;
  last = message;
  spdlog::warn("{}", message);
}

bool BlendRuns::any() const {
  std::lock_guard lock(mutex_);
  return !runs_.empty();
}

std::shared_ptr<const BlendRunPair> BlendRuns::find(const std::string& source, const std::string& target) const {
  std::vector<Run> runs;
  {
    std::lock_guard lock(mutex_);
    runs = runs_;
  }
  for (const Run& r : runs) {
    const auto key = std::make_tuple(r.name, source, target);
    {
      std::lock_guard lock(mutex_);
      const auto it = opened_.find(key);
      if (it != opened_.end()) {
        if (it->second) return it->second;
        continue;
      }
    }
    if (r.progress) {
      const auto q = r.progress->find_pair(source, target);
      if (q) return std::make_shared<const BlendRunPair>(r.name, r.progress->pair(*q));
      continue;
    }
    std::shared_ptr<const BlendRunPair> pair;
    try {
      pair = std::make_shared<const BlendRunPair>(r.name, open_run_pair(r.dir, source, target));
    } catch (const NotFound&) {
      // This run blends another pair.
    }
    std::lock_guard lock(mutex_);
    const bool current = std::any_of(runs_.begin(), runs_.end(),
                                     [&](const Run& o) { return o.name == r.name && !o.progress && o.stamp == r.stamp; });
    if (current) opened_.emplace(key, pair);
    if (pair) return pair;
  }
  return nullptr;
}

std::vector<BlendRunSummary> BlendRuns::summaries() const {
  std::lock_guard lock(mutex_);
  std::vector<BlendRunSummary> out;
  for (const Run& r : runs_) {
    const auto it = summaries_.find(r.name);
    if (it != summaries_.end()) out.push_back(it->second);
  }
  return out;
}

}  // namespace topomorph::engine
