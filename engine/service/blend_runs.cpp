// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend runs of a served RESULTS folder (design in blend_runs.h).
#include "engine/service/blend_runs.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <system_error>

#include "core/common/errors.h"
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

BlendRuns::BlendRuns(fs::path blends_dir) : dir_(std::move(blends_dir)) { rescan(); }

void BlendRuns::rescan() {
  std::vector<Run> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec)) continue;
    Run r{it->path().filename().string(), it->path(), stamp_of(it->path())};
    if (!r.stamp.empty()) found.push_back(std::move(r));
  }
  std::sort(found.begin(), found.end(), [](const Run& x, const Run& y) { return x.name < y.name; });
  std::map<std::string, BlendRunSummary> fresh;
  {
    std::lock_guard lock(mutex_);
    for (const Run& r : found) {
      const auto old = std::find_if(runs_.begin(), runs_.end(), [&](const Run& o) { return o.name == r.name; });
      if (old != runs_.end() && old->stamp == r.stamp && summaries_.count(r.name) != 0)
        fresh.emplace(r.name, summaries_.at(r.name));
    }
  }
  // New or republished runs are read outside the lock (a full hash check of blends.h5).
  std::vector<Run> served;
  for (const Run& r : found) {
    if (fresh.count(r.name) == 0) {
      try {
        fresh.emplace(r.name, summarize_run(r.name, r.dir));
        spdlog::info("blend run {}: {} pair(s), {} path(s)", r.name, fresh.at(r.name).pairs, fresh.at(r.name).paths_committed);
      } catch (const std::exception& e) {
        spdlog::warn("blend run {} not served: {}", r.name, e.what());
        continue;
      }
    }
    served.push_back(r);
  }
  std::lock_guard lock(mutex_);
  for (auto it = opened_.begin(); it != opened_.end();) {
    const std::string& run = std::get<0>(it->first);
    const auto now = std::find_if(served.begin(), served.end(), [&](const Run& r) { return r.name == run; });
    const auto before = std::find_if(runs_.begin(), runs_.end(), [&](const Run& r) { return r.name == run; });
    const bool keep = now != served.end() && before != runs_.end() && now->stamp == before->stamp;
    it = keep ? std::next(it) : opened_.erase(it);
  }
  runs_ = std::move(served);
  summaries_ = std::move(fresh);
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
    std::shared_ptr<const BlendRunPair> pair;
    try {
      pair = std::make_shared<const BlendRunPair>(r.name, open_run_pair(r.dir, source, target));
    } catch (const NotFound&) {
      // This run blends another pair.
    }
    std::lock_guard lock(mutex_);
    const bool current =
        std::any_of(runs_.begin(), runs_.end(), [&](const Run& o) { return o.name == r.name && o.stamp == r.stamp; });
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
