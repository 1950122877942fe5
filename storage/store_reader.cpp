// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the read side of a store.
#include "storage/store_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <list>
#include <mutex>
#include <shared_mutex>
#include <unordered_map>

#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "storage/batch_file.h"
#include "storage/batch_log.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5Dataset;
using detail::H5File;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kCachedBatches = 64;

/// A bit per canonical pair with O(1) rank (pairs present before a given one).
class RankedBits {
 public:
  explicit RankedBits(std::uint64_t bits = 0) : words_((bits + 63) / 64, 0) {}
  void set(std::uint64_t k) { words_[k / 64] |= std::uint64_t{1} << (k % 64); }
  void finish() {
    before_.assign(words_.size() + 1, 0);
    for (std::size_t w = 0; w < words_.size(); ++w)
      before_[w + 1] = before_[w] + static_cast<std::uint64_t>(std::popcount(words_[w]));
  }
  [[nodiscard]] bool test(std::uint64_t k) const { return (words_[k / 64] >> (k % 64)) & 1u; }
  [[nodiscard]] std::uint64_t rank(std::uint64_t k) const {
    const std::uint64_t below = words_[k / 64] & ((std::uint64_t{1} << (k % 64)) - 1);
    return before_[k / 64] + static_cast<std::uint64_t>(std::popcount(below));
  }

 private:
  std::vector<std::uint64_t> words_;
  std::vector<std::uint64_t> before_;
};

/// The source and target columns of a pair row (HDF5 converts compound fields by name).
struct PairKey {
  std::uint32_t source;
  std::uint32_t target;
};

detail::H5Id pair_key_type() {
  detail::H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(PairKey)), H5Tclose);
  H5Tinsert(t.get(), "source", offsetof(PairKey, source), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "target", offsetof(PairKey, target), H5T_NATIVE_UINT32);
  return t;
}

/// results.h5, opened once: its matrices and indices in memory, its tables open for row reads.
struct ResultsFile {
  H5File file;
  H5Dataset pairs, part_pairs, unmatched, errors;
  std::uint64_t pair_rows = 0;
  bool complete = false;
  std::vector<std::uint64_t> row_offsets;
  RankedBits present;                     ///< which canonical pairs have a row (partial files only)
  std::vector<std::uint64_t> error_rows;  ///< pair_row of each error row, ascending
};

PairRecord record_from_rows(const schema::PairRow& row, std::vector<schema::PartPairRow> part_pairs,
                            std::vector<schema::UnmatchedRow> unmatched) {
  PairRecord r;
  r.source = row.source;
  r.target = row.target;
  r.ok = row.status == static_cast<std::uint8_t>(schema::PairStatus::Ok);
  r.reversed = row.reversed != 0;
  r.target_turns = row.target_turns;
  r.energy = row.energy;
  r.energy_forward = row.energy_forward;
  r.energy_backward = row.energy_backward;
  r.deformation = row.deformation;
  r.connectivity = row.connectivity;
  r.split = row.split;
  r.part_pairs = std::move(part_pairs);
  r.unmatched = std::move(unmatched);
  return r;
}

}  // namespace

struct StoreReader::Impl {
  fs::path dir;
  Options options;
  AllPairsManifest manifest;
  std::uint64_t n = 0;

  mutable std::shared_mutex mutex;   ///< guards everything below (shared for queries)
  std::uintmax_t journal_bytes = 0;  ///< whole journal bytes taken in so far
  std::optional<ResultsFile> results;
  std::string results_problem = "results.h5 not written yet";
  std::vector<double> distance;  ///< n × n
  struct BatchRef {
    std::uint32_t batch;
    std::uint32_t row;
  };
  std::unordered_map<std::uint64_t, BatchRef> overlay;  ///< pairs of batches newer than results.h5
  std::vector<std::string> overlay_batches;
  std::uint64_t overlay_failed = 0;
  /// Overlay pairs that results.h5 does not hold: what the overlay adds to the committed count.
  /// A pair is counted once however many batches carry it (a duplicated journal line, a batch
  /// recomputed after a resume), so the count never exceeds the pairs of the run.
  std::uint64_t overlay_new = 0;
  std::uint64_t results_failed = 0;
  std::vector<std::string> lost;

  mutable std::mutex h5_mutex;  ///< serialises reads of the open results datasets
  mutable std::mutex cache_mutex;
  mutable std::list<std::pair<std::string, std::shared_ptr<const BatchContents>>> cache;  ///< most recent first

  [[nodiscard]] std::shared_ptr<const BatchContents> batch(const std::string& name) const {
    {
      std::lock_guard lock(cache_mutex);
      for (auto it = cache.begin(); it != cache.end(); ++it)
        if (it->first == name) {
          cache.splice(cache.begin(), cache, it);
          return cache.front().second;
        }
    }
    auto contents = std::make_shared<const BatchContents>(read_batch_file(batch_path(dir, name)));
    std::lock_guard lock(cache_mutex);
    cache.emplace_front(name, contents);
    if (cache.size() > kCachedBatches) cache.pop_back();
    return contents;
  }

  void check_ids(std::uint32_t i, std::uint32_t j) const {
    if (i >= n || j >= n)
      throw NotFound(fmt::format("{}: no shape {} (the store has {} shapes)", dir.string(), std::max(i, j), n));
  }
};

namespace {

/// Opens and indexes results.h5, or explains why it cannot be served.
std::optional<ResultsFile> open_results(const fs::path& dir, const Journal& journal, bool verify, std::uint64_t n,
                                        std::vector<double>& distance, std::uint64_t& failed, std::string& problem) {
  const fs::path path = dir / schema::kResultsFile;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    problem = "results.h5 not written yet";
    return std::nullopt;
  }
  if (verify) {
    const JournalEntry* sealed = last_publish(journal, schema::kResultsFile);
    if (sealed == nullptr) {
      problem = "results.h5 has no publish line in the journal (written by a run that stopped while publishing it)";
      return std::nullopt;
    }
    if (file_hash(path) != sealed->hash) {
      problem = "results.h5 differs from its journaled hash (damaged or replaced); `allpairs --resume` rebuilds it";
      return std::nullopt;
    }
  }
  try {
    H5File file = H5File::open_read(path);
    if (file.read_attr_u64("/", schema::kAttrVersion) != static_cast<std::uint64_t>(schema::kVersion))
      throw StoreError(path.string() + ": another schema version");
    if (file.read_attr_u64("/", schema::kAttrShapeCount) != n)
      throw StoreError(path.string() + ": shape count differs from the manifest");
    ResultsFile r{std::move(file), {}, {}, {}, {}, 0, false, {}, RankedBits(), {}};
    r.pairs = r.file.open_dataset(schema::kCorrPairs);
    r.part_pairs = r.file.open_dataset(schema::kCorrPartPairs);
    r.unmatched = r.file.open_dataset(schema::kCorrUnmatched);
    r.errors = r.file.open_dataset(schema::kCorrErrors);
    r.pair_rows = r.pairs.dims().at(0);
    r.complete = r.pair_rows == pair_count(n);
    r.row_offsets = r.file.read_vector<std::uint64_t>(schema::kCorrRowOffsets, H5T_NATIVE_UINT64);
    if (r.row_offsets.size() != n + 1 || r.row_offsets.back() != r.pair_rows)
      throw StoreError(path.string() + ": row_offsets do not cover the pairs");
    distance = r.file.read_vector<double>(schema::kDistance, H5T_NATIVE_DOUBLE);
    if (distance.size() != n * n) throw StoreError(path.string() + ": distance matrix is not n × n");
    if (!r.complete) {
      // Which pairs have rows: read the key columns once, in chunk-sized steps.
      r.present = RankedBits(pair_count(n));
      const auto kt = pair_key_type();
      std::vector<PairKey> keys(schema::kTableChunkRows);
      for (std::uint64_t first = 0; first < r.pair_rows; first += keys.size()) {
        const std::size_t count = static_cast<std::size_t>(std::min<std::uint64_t>(keys.size(), r.pair_rows - first));
        r.pairs.read_rows(kt.get(), keys.data(), first, count);
        for (std::size_t k = 0; k < count; ++k) {
          if (!(keys[k].source < keys[k].target && keys[k].target < n))
            throw StoreError(path.string() + ": pair row out of range");
          r.present.set(pair_index(keys[k].source, keys[k].target, n));
        }
      }
      r.present.finish();
    }
    const auto et = detail::error_row_type();
    const std::uint64_t error_count = r.errors.dims().at(0);
    std::vector<schema::ErrorRow> buffer(256);
    for (std::uint64_t first = 0; first < error_count; first += buffer.size()) {
      const std::size_t count = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), error_count - first));
      r.errors.read_rows(et.get(), buffer.data(), first, count);
      for (std::size_t k = 0; k < count; ++k) r.error_rows.push_back(buffer[k].pair_row);
    }
    if (!std::is_sorted(r.error_rows.begin(), r.error_rows.end())) throw StoreError(path.string() + ": error rows out of order");
    failed = error_count;
    problem.clear();
    return r;
  } catch (const Error& e) {
    problem = std::string("results.h5 cannot be served: ") + e.what();
    distance.clear();
    return std::nullopt;
  }
}

}  // namespace

StoreReader::StoreReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StoreReader::~StoreReader() = default;

std::unique_ptr<StoreReader> StoreReader::open(const fs::path& dir, const Options& options) {
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->options = options;
  impl->manifest = read_allpairs_manifest(dir);
  impl->n = impl->manifest.shapes.size();
  impl->distance.assign(impl->n * impl->n, kNaN);
  for (std::uint64_t i = 0; i < impl->n; ++i) impl->distance[i * impl->n + i] = 0.0;
  std::unique_ptr<StoreReader> reader(new StoreReader(std::move(impl)));
  reader->refresh();
  return reader;
}

bool StoreReader::refresh() {
  Impl& s = *impl_;
  const fs::path jpath = s.dir / schema::kJournalFile;
  std::uintmax_t from = 0;
  {
    std::shared_lock lock(s.mutex);
    from = s.journal_bytes;
  }
  // A journal shorter than what was taken in was rewritten by a resume that set lost batches
  // aside: start over from its first line.
  std::error_code ec;
  if (from > 0 && fs::file_size(jpath, ec) < from) from = 0;
  const Journal fresh = read_journal(jpath, from);
  if (fresh.entries.empty() && from > 0) return false;

  // Whether a consolidated file was published among the new lines: then it holds every batch
  // journaled before it, and only the batches after its last publish line are newer.
  std::size_t first_new_commit = 0;
  bool republished = false;
  for (std::size_t k = 0; k < fresh.entries.size(); ++k)
    if (fresh.entries[k].kind == JournalEntry::Kind::Publish && fresh.entries[k].file == schema::kResultsFile) {
      republished = true;
      first_new_commit = k + 1;
    }

  std::optional<ResultsFile> results;
  std::vector<double> distance;
  std::uint64_t results_failed = 0;
  std::string problem;
  if (republished || from == 0) {
    const Journal whole = read_journal(jpath);
    results = open_results(s.dir, whole, s.options.verify_results, s.n, distance, results_failed, problem);
    if (!results) {
      // Not servable: every committed batch is served from the batches instead.
      first_new_commit = 0;
      distance.assign(s.n * s.n, kNaN);
      for (std::uint64_t i = 0; i < s.n; ++i) distance[i * s.n + i] = 0.0;
    }
  }
  const bool restart = republished || from == 0;
  const std::vector<JournalEntry> commits = [&] {
    std::vector<JournalEntry> out;
    if (restart && !results && from > 0) {
      // A new results.h5 that cannot be served: rebuild the overlay from every commit.
      for (const JournalEntry& e : read_journal(jpath).entries)
        if (e.kind == JournalEntry::Kind::Commit) out.push_back(e);
      return out;
    }
    for (std::size_t k = restart ? first_new_commit : 0; k < fresh.entries.size(); ++k)
      if (fresh.entries[k].kind == JournalEntry::Kind::Commit) out.push_back(fresh.entries[k]);
    return out;
  }();

  // Read the new batches outside the lock (verified against their journal hash first).
  struct Loaded {
    std::string name;
    BatchContents contents;
    std::vector<PairRecord> records;
  };
  std::vector<Loaded> loaded;
  std::vector<std::string> lost;
  for (const JournalEntry& e : commits) {
    const fs::path path = batch_path(s.dir, e.file);
    try {
      if (!fs::exists(path, ec)) throw StoreError(path.string() + ": journaled but missing");
      if (file_hash(path) != e.hash) throw StoreError(path.string() + ": content differs from the journal's hash (damaged)");
      Loaded l{e.file, read_batch_file(path), {}};
      for (std::size_t r = 0; r < l.contents.size(); ++r) {
        PairRecord rec = decode_pair_record(l.contents.record(r));
        if (!(rec.source < rec.target && rec.target < s.n) || pair_index(rec.source, rec.target, s.n) != l.contents.tasks[r])
          throw StoreError(path.string() + ": record " + std::to_string(r) + " does not match its task id");
        l.records.push_back(std::move(rec));
      }
      loaded.push_back(std::move(l));
    } catch (const Error& err) {
      if (!s.options.skip_damaged_batches) throw;
      lost.push_back(err.what());
    }
  }

  std::unique_lock lock(s.mutex);
  if (restart) {
    s.results = std::move(results);
    s.results_problem = problem;
    s.results_failed = results_failed;
    s.distance = std::move(distance);
    s.overlay.clear();
    s.overlay_batches.clear();
    s.overlay_failed = 0;
    s.overlay_new = 0;
    s.lost.clear();
  }
  s.lost.insert(s.lost.end(), lost.begin(), lost.end());
  for (Loaded& l : loaded) {
    const auto b = static_cast<std::uint32_t>(s.overlay_batches.size());
    s.overlay_batches.push_back(l.name);
    for (std::size_t r = 0; r < l.records.size(); ++r) {
      const PairRecord& rec = l.records[r];
      const std::uint64_t task = l.contents.tasks[r];
      const bool in_results = s.results && (s.results->complete || s.results->present.test(task));
      const bool seen = s.overlay.count(task) > 0;
      s.overlay[task] = {b, static_cast<std::uint32_t>(r)};
      if (!in_results && !seen) {
        ++s.overlay_new;
        if (!rec.ok) ++s.overlay_failed;
      }
      s.distance[rec.source * s.n + rec.target] = s.distance[rec.target * s.n + rec.source] = rec.ok ? rec.energy : kNaN;
    }
  }
  s.journal_bytes = fresh.whole_bytes;
  return true;
}

const fs::path& StoreReader::dir() const { return impl_->dir; }
const AllPairsManifest& StoreReader::manifest() const { return impl_->manifest; }
std::uint32_t StoreReader::shape_count() const { return static_cast<std::uint32_t>(impl_->n); }

std::uint32_t StoreReader::shape_id(const std::string& name) const {
  const auto& shapes = impl_->manifest.shapes;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].name == name) return static_cast<std::uint32_t>(i);
  throw NotFound(impl_->dir.string() + ": no shape named '" + name + "'");
}

std::uint64_t StoreReader::pair_total() const { return pair_count(impl_->n); }

std::uint64_t StoreReader::pairs_committed() const {
  std::shared_lock lock(impl_->mutex);
  return (impl_->results ? impl_->results->pair_rows : 0) + impl_->overlay_new;
}

std::uint64_t StoreReader::pairs_failed() const {
  std::shared_lock lock(impl_->mutex);
  return impl_->results_failed + impl_->overlay_failed;
}

bool StoreReader::has_results() const {
  std::shared_lock lock(impl_->mutex);
  return impl_->results.has_value();
}

std::string StoreReader::results_problem() const {
  std::shared_lock lock(impl_->mutex);
  return impl_->results_problem;
}

std::uint64_t StoreReader::results_pairs() const {
  std::shared_lock lock(impl_->mutex);
  return impl_->results ? impl_->results->pair_rows : 0;
}

std::size_t StoreReader::overlay_batches() const {
  std::shared_lock lock(impl_->mutex);
  return impl_->overlay_batches.size();
}

std::vector<std::string> StoreReader::lost_batches() const {
  std::shared_lock lock(impl_->mutex);
  return impl_->lost;
}

double StoreReader::distance(std::uint32_t i, std::uint32_t j) const {
  impl_->check_ids(i, j);
  std::shared_lock lock(impl_->mutex);
  return impl_->distance[i * impl_->n + j];
}

std::vector<double> StoreReader::distance_row(std::uint32_t i) const {
  impl_->check_ids(i, i);
  std::shared_lock lock(impl_->mutex);
  const auto begin = impl_->distance.begin() + static_cast<std::ptrdiff_t>(i * impl_->n);
  return {begin, begin + static_cast<std::ptrdiff_t>(impl_->n)};
}

double StoreReader::directed_energy(std::uint32_t i, std::uint32_t j) const {
  if (i == j) {
    impl_->check_ids(i, j);
    return 0.0;
  }
  const auto record = pair(i, j);
  if (!record || !record->ok) return kNaN;
  return i < j ? record->energy_forward : record->energy_backward;
}

std::optional<PairRecord> StoreReader::pair(std::uint32_t i, std::uint32_t j) const {
  const Impl& s = *impl_;
  s.check_ids(i, j);
  if (i == j) return std::nullopt;
  if (i > j) std::swap(i, j);
  const std::uint64_t k = pair_index(i, j, s.n);
  std::shared_lock lock(s.mutex);
  if (const auto it = s.overlay.find(k); it != s.overlay.end()) {
    const auto contents = s.batch(s.overlay_batches[it->second.batch]);
    return decode_pair_record(contents->record(it->second.row));
  }
  if (!s.results) return std::nullopt;
  const ResultsFile& r = *s.results;
  std::uint64_t row = k;
  if (!r.complete) {
    if (!r.present.test(k)) return std::nullopt;
    row = r.present.rank(k);
  }
  std::lock_guard h5(s.h5_mutex);
  const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type();
  schema::PairRow pr;
  r.pairs.read_rows(pt.get(), &pr, row, 1);
  if (pr.source != i || pr.target != j)
    throw StoreError(fmt::format("{}: row {} holds pair ({}, {}), expected ({}, {})", (s.dir / schema::kResultsFile).string(),
                                 row, pr.source, pr.target, i, j));
  std::vector<schema::PartPairRow> part_pairs(pr.part_pair_count);
  r.part_pairs.read_rows(ppt.get(), part_pairs.data(), pr.part_pair_begin, pr.part_pair_count);
  std::vector<schema::UnmatchedRow> unmatched(pr.unmatched_count);
  r.unmatched.read_rows(ut.get(), unmatched.data(), pr.unmatched_begin, pr.unmatched_count);
  PairRecord out = record_from_rows(pr, std::move(part_pairs), std::move(unmatched));
  if (!out.ok) {
    const auto it = std::lower_bound(r.error_rows.begin(), r.error_rows.end(), row);
    if (it != r.error_rows.end() && *it == row) {
      const auto et = detail::error_row_type();
      schema::ErrorRow e;
      r.errors.read_rows(et.get(), &e, static_cast<std::size_t>(it - r.error_rows.begin()), 1);
      out.error.assign(e.message, strnlen(e.message, sizeof e.message));
    }
  }
  return out;
}

std::vector<PairRecord> StoreReader::row_pairs(std::uint32_t i) const {
  const Impl& s = *impl_;
  s.check_ids(i, i);
  std::vector<PairRecord> from_results, from_batches;
  std::shared_lock lock(s.mutex);
  if (!s.overlay.empty())
    for (std::uint32_t j = i + 1; j < s.n; ++j)
      if (const auto it = s.overlay.find(pair_index(i, j, s.n)); it != s.overlay.end())
        from_batches.push_back(decode_pair_record(s.batch(s.overlay_batches[it->second.batch])->record(it->second.row)));
  if (s.results) {
    const ResultsFile& r = *s.results;
    const std::uint64_t first = r.row_offsets[i], count = r.row_offsets[i + 1] - first;
    if (count > 0) {
      std::lock_guard h5(s.h5_mutex);
      const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type();
      std::vector<schema::PairRow> rows(count);
      r.pairs.read_rows(pt.get(), rows.data(), first, count);
      // The row's CSR ranges follow each other (consolidation writes them in pair order).
      const std::uint64_t pp_first = rows.front().part_pair_begin, um_first = rows.front().unmatched_begin;
      const std::uint64_t pp_end = rows.back().part_pair_begin + rows.back().part_pair_count;
      const std::uint64_t um_end = rows.back().unmatched_begin + rows.back().unmatched_count;
      if (pp_end < pp_first || um_end < um_first)
        throw StoreError(
            fmt::format("{}: correspondence rows of source {} out of order", (s.dir / schema::kResultsFile).string(), i));
      std::vector<schema::PartPairRow> part_pairs(pp_end - pp_first);
      r.part_pairs.read_rows(ppt.get(), part_pairs.data(), pp_first, part_pairs.size());
      std::vector<schema::UnmatchedRow> unmatched(um_end - um_first);
      r.unmatched.read_rows(ut.get(), unmatched.data(), um_first, unmatched.size());
      const auto et = detail::error_row_type();
      for (std::uint64_t k = 0; k < count; ++k) {
        const schema::PairRow& pr = rows[k];
        if (pr.source != i || pr.target <= i || pr.target >= s.n || pr.part_pair_begin < pp_first ||
            pr.part_pair_begin + pr.part_pair_count > pp_end || pr.unmatched_begin < um_first ||
            pr.unmatched_begin + pr.unmatched_count > um_end)
          throw StoreError(fmt::format("{}: row {} does not belong to source {} or its ranges are out of bounds",
                                       (s.dir / schema::kResultsFile).string(), first + k, i));
        const auto pp = part_pairs.begin() + static_cast<std::ptrdiff_t>(pr.part_pair_begin - pp_first);
        const auto um = unmatched.begin() + static_cast<std::ptrdiff_t>(pr.unmatched_begin - um_first);
        PairRecord out = record_from_rows(pr, {pp, pp + pr.part_pair_count}, {um, um + pr.unmatched_count});
        if (!out.ok) {
          const auto it = std::lower_bound(r.error_rows.begin(), r.error_rows.end(), first + k);
          if (it != r.error_rows.end() && *it == first + k) {
            schema::ErrorRow e;
            r.errors.read_rows(et.get(), &e, static_cast<std::size_t>(it - r.error_rows.begin()), 1);
            out.error.assign(e.message, strnlen(e.message, sizeof e.message));
          }
        }
        from_results.push_back(std::move(out));
      }
    }
  }
  if (from_batches.empty()) return from_results;
  // A pair lives in results.h5 or in a newer batch; the batch wins as in pair().
  std::vector<PairRecord> merged;
  merged.reserve(from_results.size() + from_batches.size());
  std::size_t a = 0, b = 0;
  while (a < from_results.size() || b < from_batches.size()) {
    if (b == from_batches.size() || (a < from_results.size() && from_results[a].target < from_batches[b].target)) {
      merged.push_back(std::move(from_results[a++]));
    } else {
      if (a < from_results.size() && from_results[a].target == from_batches[b].target) ++a;
      merged.push_back(std::move(from_batches[b++]));
    }
  }
  return merged;
}

}  // namespace topomorph::storage
