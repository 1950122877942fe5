// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `store info`.
#include "storage/store_info.h"

#include <set>
#include <string>

#include "core/common/errors.h"
#include "storage/analysis_store.h"
#include "storage/batch_log.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"
#include "storage/store_reader.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

StoreInfo read_store_info(const fs::path& dir) {
  const auto reader = StoreReader::open(dir, {.verify_results = true, .skip_damaged_batches = true});
  StoreInfo info;
  info.manifest = reader->manifest();
  info.fingerprint = info.manifest.fingerprint();
  info.pair_total = reader->pair_total();
  info.pairs_committed = reader->pairs_committed();
  info.pairs_failed = reader->pairs_failed();
  info.has_results = reader->has_results();
  info.results_pairs = reader->results_pairs();
  info.results_problem = reader->results_problem();
  info.lost_batches = reader->lost_batches();

  const Journal journal = read_journal(dir / schema::kJournalFile);
  // Distinct batch files: a duplicated journal line is not a second batch.
  std::set<std::string> batch_files;
  for (const JournalEntry& e : journal.entries)
    if (e.kind == JournalEntry::Kind::Commit) batch_files.insert(e.file);
  info.batches = batch_files.size();
  info.batches -= std::min<std::uint64_t>(info.batches, info.lost_batches.size());

  // timing.h5 is read only when it is the file its publish line names.
  const fs::path timing = dir / schema::kTimingFile;
  std::error_code ec;
  const JournalEntry* sealed = last_publish(journal, schema::kTimingFile);
  if (sealed != nullptr && fs::exists(timing, ec) && file_hash(timing) == sealed->hash) {
    const detail::H5File t = detail::H5File::open_read(timing);
    info.timing = RunTiming{t.read_attr_f64("/", schema::kAttrWallSeconds),
                            static_cast<std::uint32_t>(t.read_attr_u64("/", schema::kAttrRanks)),
                            static_cast<std::uint32_t>(t.read_attr_u64("/", schema::kAttrThreads))};
  }
  // The analysis run: served only when analysis.h5 is the file its journal published.
  if (fs::exists(dir / schema::kAnalysisDir, ec)) {
    try {
      const auto analysis = AnalysisReader::open(dir);
      info.analysis = analysis->manifest();
      const JournalEntry* results = info.has_results ? last_publish(journal, schema::kResultsFile) : nullptr;
      info.analysis_stale = info.analysis->source_pairs != info.pairs_committed ||
                            info.analysis->source_results_hash != (results != nullptr ? results->hash : "");
    } catch (const Error& e) {
      info.analysis_problem = e.what();
    }
  }
  return info;
}

}  // namespace topomorph::storage
