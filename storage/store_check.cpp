// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `store check`.
#include "storage/store_check.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>

#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "storage/allpairs_manifest.h"
#include "storage/analysis_check.h"
#include "storage/batch_file.h"
#include "storage/batch_log.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/pair_record.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5File;

namespace {

bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Problems of one pair's record, whatever file it came from.
void check_record(const PairRecord& r, const std::vector<std::uint32_t>& part_counts, const std::string& where,
                  std::vector<std::string>& problems) {
  const std::string pair = fmt::format("{}: pair ({}, {})", where, r.source, r.target);
  if (r.ok) {
    if (!std::isfinite(r.energy) || !std::isfinite(r.energy_forward) || !std::isfinite(r.energy_backward))
      problems.push_back(pair + ": ok but an energy is not finite");
    if (r.part_pairs.empty() && r.unmatched.empty()) problems.push_back(pair + ": ok but has no correspondence");
    if (r.target_turns > 3) problems.push_back(pair + ": target_turns out of range");
    for (const schema::PartPairRow& m : r.part_pairs) {
      if ((m.source_part != schema::kNoPart && m.source_part >= part_counts[r.source]) ||
          (m.target_part != schema::kNoPart && m.target_part >= part_counts[r.target])) {
        problems.push_back(pair +
                           fmt::format(": part pair ({}, {}) names a part the shapes do not have", m.source_part, m.target_part));
        break;
      }
      if (m.kind > static_cast<std::uint8_t>(schema::MatchKind::ToNothing) || m.origin > 3 || m.split > 2) {
        problems.push_back(pair + ": part pair with an unknown kind, origin or split");
        break;
      }
    }
    for (const schema::UnmatchedRow& u : r.unmatched)
      if (u.side > 1 || u.part >= part_counts[u.side == 0 ? r.source : r.target]) {
        problems.push_back(pair + fmt::format(": unmatched part {} is not a part of its shape", u.part));
        break;
      }
  } else if (r.error.empty()) {
    problems.push_back(pair + ": failed but has no error message");
  }
}

/// The file's hash against its last publish line; empty when it matches.
std::string sealed_problem(const fs::path& dir, const Journal& journal, const std::string& name) {
  const JournalEntry* sealed = last_publish(journal, name);
  if (sealed == nullptr) return name + ": no publish line in the journal (its run stopped while publishing it)";
  std::error_code ec;
  const auto size = fs::file_size(dir / name, ec);
  if (ec || size != sealed->count || file_hash(dir / name) != sealed->hash)
    return name + ": differs from its journaled hash (damaged or replaced); `topomorph allpairs --resume` rebuilds it";
  return {};
}

void check_results(const fs::path& dir, const AllPairsManifest& m, const std::vector<bool>& committed,
                   std::uint64_t committed_count, StoreCheck& check) {
  const std::uint64_t n = m.shapes.size();
  std::vector<std::uint32_t> part_counts;
  for (const StoreShape& s : m.shapes) part_counts.push_back(s.part_count);
  const H5File f = H5File::open_read(dir / schema::kResultsFile);
  const std::string where = schema::kResultsFile;
  auto problem = [&](const std::string& what) { check.problems.push_back(where + ": " + what); };
  if (f.read_attr_string("/", schema::kAttrFingerprint) != m.fingerprint()) problem("belongs to another collection");
  if (f.read_attr_string("/", schema::kAttrMethod) != m.method || f.read_attr_u64("/", schema::kAttrSeed) != m.seed)
    problem("method or seed differ from the manifest");
  if (f.read_attr_u64("/", schema::kAttrShapeCount) != n) problem("shape count differs from the manifest");
  // The shapes as the manifest records them (the file is self-contained: a reader trusts these).
  const auto names = f.read_strings(schema::kShapeNames);
  const auto parts = f.read_vector<std::uint32_t>(schema::kShapePartCounts, H5T_NATIVE_UINT32);
  const auto graph_offsets = f.read_vector<std::uint64_t>(schema::kShapeGraphOffsets, H5T_NATIVE_UINT64);
  const auto graph_bytes = f.dims(schema::kShapeGraphBytes);
  std::string graphs(graph_bytes.empty() ? 0 : static_cast<std::size_t>(graph_bytes[0]), '\0');
  f.read_array(schema::kShapeGraphBytes, H5T_NATIVE_UINT8, graphs.data(), graphs.size(), 1);
  if (names.size() != n || parts.size() != n || graph_offsets.size() != n + 1 || graph_offsets.back() != graphs.size()) {
    problem("/shapes tables do not have one entry per shape");
  } else {
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::string_view graph = std::string_view(graphs).substr(graph_offsets[i], graph_offsets[i + 1] - graph_offsets[i]);
      if (names[i] != m.shapes[i].name || parts[i] != m.shapes[i].part_count || graph != m.shapes[i].graph_json) {
        problem(fmt::format("shape {} ('{}') differs from the manifest", i, m.shapes[i].name));
        break;
      }
    }
  }

  const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type(),
             et = detail::error_row_type();
  const auto rows = f.read_vector<schema::PairRow>(schema::kCorrPairs, pt.get());
  const auto part_pairs = f.read_vector<schema::PartPairRow>(schema::kCorrPartPairs, ppt.get());
  const auto unmatched = f.read_vector<schema::UnmatchedRow>(schema::kCorrUnmatched, ut.get());
  const auto errors = f.read_vector<schema::ErrorRow>(schema::kCorrErrors, et.get());
  const auto offsets = f.read_vector<std::uint64_t>(schema::kCorrRowOffsets, H5T_NATIVE_UINT64);
  const auto dist = f.read_vector<double>(schema::kDistance, H5T_NATIVE_DOUBLE);
  const auto directed = f.read_vector<double>(schema::kDirectedEnergy, H5T_NATIVE_DOUBLE);
  if (f.read_attr_u64("/", schema::kAttrPairsCommitted) != rows.size()) problem("pairs_committed differs from its pair rows");
  if (rows.size() != committed_count)
    check.notes.push_back(fmt::format("{} holds {} pairs, the journal {}: consolidate with allpairs --resume", where, rows.size(),
                                      committed_count));
  if (offsets.size() != n + 1 || offsets.back() != rows.size()) problem("row_offsets do not cover the pairs");
  if (dist.size() != n * n || directed.size() != n * n) {
    problem("matrices are not n × n");
    return;
  }
  std::vector<bool> in_results(pair_count(n), false);
  std::uint64_t pp = 0, um = 0, prev = 0, error_index = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const schema::PairRow& r = rows[k];
    if (!(r.source < r.target && r.target < n)) {
      problem(fmt::format("pair row {} out of range", k));
      return;
    }
    const std::uint64_t idx = pair_index(r.source, r.target, n);
    if (k > 0 && idx <= prev) problem(fmt::format("pair ({}, {}) out of canonical order", r.source, r.target));
    prev = idx;
    in_results[idx] = true;
    if (offsets.size() == n + 1 && !(offsets[r.source] <= k && k < offsets[r.source + 1]))
      problem(fmt::format("row_offsets miss pair ({}, {})", r.source, r.target));
    if (r.part_pair_begin != pp || r.unmatched_begin != um)
      problem(fmt::format("pair ({}, {}): correspondence rows are not contiguous", r.source, r.target));
    pp = r.part_pair_begin + r.part_pair_count;
    um = r.unmatched_begin + r.unmatched_count;
    if (pp > part_pairs.size() || um > unmatched.size()) {
      problem(fmt::format("pair ({}, {}): correspondence rows past the end of the table", r.source, r.target));
      return;
    }
    PairRecord rec;
    rec.source = r.source;
    rec.target = r.target;
    rec.ok = r.status == static_cast<std::uint8_t>(schema::PairStatus::Ok);
    rec.target_turns = r.target_turns;
    rec.energy = r.energy;
    rec.energy_forward = r.energy_forward;
    rec.energy_backward = r.energy_backward;
    rec.part_pairs.assign(part_pairs.begin() + static_cast<std::ptrdiff_t>(r.part_pair_begin),
                          part_pairs.begin() + static_cast<std::ptrdiff_t>(pp));
    rec.unmatched.assign(unmatched.begin() + static_cast<std::ptrdiff_t>(r.unmatched_begin),
                         unmatched.begin() + static_cast<std::ptrdiff_t>(um));
    if (!rec.ok) {
      if (error_index < errors.size() && errors[error_index].pair_row == k) {
        rec.error.assign(errors[error_index].message, strnlen(errors[error_index].message, sizeof errors[error_index].message));
        ++error_index;
      }
    }
    check_record(rec, part_counts, where, check.problems);
    if (!same_double(dist[r.source * n + r.target], rec.ok ? r.energy : nan) ||
        !same_double(dist[r.target * n + r.source], rec.ok ? r.energy : nan) ||
        !same_double(directed[r.source * n + r.target], rec.ok ? r.energy_forward : nan) ||
        !same_double(directed[r.target * n + r.source], rec.ok ? r.energy_backward : nan))
      problem(fmt::format("matrices disagree with the record of pair ({}, {})", r.source, r.target));
  }
  if (error_index != errors.size()) problem("error rows that belong to no failed pair, or out of order");
  if (pp != part_pairs.size() || um != unmatched.size()) problem("correspondence tables hold rows no pair owns");
  for (std::uint64_t i = 0; i < n; ++i) {
    if (dist[i * n + i] != 0.0 || directed[i * n + i] != 0.0) problem(fmt::format("diagonal entry {} is not 0", i));
    for (std::uint64_t j = i + 1; j < n; ++j) {
      const std::uint64_t idx = pair_index(i, j, n);
      if (!in_results[idx] && !(std::isnan(dist[i * n + j]) && std::isnan(dist[j * n + i])))
        problem(fmt::format("distance ({}, {}) set but the pair has no record", i, j));
      if (!in_results[idx] && committed[idx] && rows.size() == committed_count)
        problem(fmt::format("committed pair ({}, {}) is missing", i, j));
      if (in_results[idx] && !committed[idx]) problem(fmt::format("pair ({}, {}) is in no committed batch", i, j));
    }
  }
}

}  // namespace

StoreCheck check_store(const fs::path& dir) {
  StoreCheck check;
  const AllPairsManifest m = read_allpairs_manifest(dir);
  const std::uint64_t n = m.shapes.size();
  std::vector<std::uint32_t> part_counts;
  for (const StoreShape& s : m.shapes) part_counts.push_back(s.part_count);

  Journal journal;
  try {
    journal = read_journal(dir / schema::kJournalFile);
  } catch (const Error& e) {
    check.problems.push_back(e.what());
    return check;
  }
  if (journal.file_bytes != journal.whole_bytes)
    check.notes.push_back("journal.log ends in a torn line (a run was killed while committing); the next --resume cuts it");

  std::vector<bool> seen(pair_count(n), false);
  std::uint64_t committed = 0;
  std::set<std::string> journaled, seqs;
  for (const JournalEntry& e : journal.entries) {
    if (e.kind != JournalEntry::Kind::Commit) continue;
    ++check.batches_checked;
    if (!journaled.insert(e.file).second) {
      check.problems.push_back(e.file + ": journaled twice");
      continue;
    }
    const fs::path path = batch_path(dir, e.file);
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      check.problems.push_back(e.file + ": journaled but missing (`allpairs --resume` recomputes its pairs)");
      continue;
    }
    // The hash before HDF5 parses anything: the library is not hardened against damaged files.
    if (file_hash(path) != e.hash) {
      check.problems.push_back(e.file +
                               ": content differs from the journal's hash (modified or damaged; `allpairs --resume` "
                               "recomputes its pairs)");
      continue;
    }
    try {
      const BatchContents b = read_batch_file(path);
      if (b.header.run_kind != schema::kRunAllPairs || b.header.fingerprint != m.run_fingerprint())
        check.problems.push_back(e.file + ": belongs to another run");
      if (b.size() != e.count)
        check.problems.push_back(fmt::format("{}: {} pairs but the journal says {}", e.file, b.size(), e.count));
      for (std::size_t r = 0; r < b.size(); ++r) {
        const std::uint64_t task = b.tasks[r];
        if (task >= pair_count(n)) {
          check.problems.push_back(fmt::format("{}: task {} out of range", e.file, task));
          continue;
        }
        const PairRecord rec = decode_pair_record(b.record(r));
        const auto [i, j] = pair_at(task, n);
        if (rec.source != i || rec.target != j) {
          check.problems.push_back(fmt::format("{}: record of task {} is pair ({}, {})", e.file, task, rec.source, rec.target));
          continue;
        }
        check_record(rec, part_counts, e.file, check.problems);
        if (seen[task]) check.problems.push_back(fmt::format("{}: pair ({}, {}) is committed twice", e.file, i, j));
        seen[task] = true;
        ++committed;
        ++check.pairs_checked;
      }
    } catch (const Error& err) {
      check.problems.push_back(e.file + ": " + err.what());
    }
  }
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir / schema::kBatchDir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".lost-"))
      check.notes.push_back(name + ": a damaged batch a resume set aside (its pairs were computed again)");
    else if (!journaled.contains(name))
      check.notes.push_back(name + ": not in the journal (a batch in flight when a run stopped); ignored");
  }

  for (const char* name : {schema::kResultsFile, schema::kTimingFile}) {
    if (!fs::exists(dir / name, ec)) {
      if (std::string(name) == schema::kResultsFile)
        check.notes.push_back(std::string(name) + " not written yet (run allpairs --resume to finish and consolidate)");
      continue;
    }
    if (const std::string why = sealed_problem(dir, journal, name); !why.empty()) {
      check.problems.push_back(why);
      continue;
    }
    if (std::string(name) != schema::kResultsFile) continue;
    try {
      check_results(dir, m, seen, committed, check);
    } catch (const Error& err) {
      check.problems.push_back(std::string(name) + ": " + err.what());
    }
  }
  // The analysis run, when the store has one.
  AnalysisCheck analysis = check_analysis(dir);
  check.analysis_checked = analysis.present;
  check.problems.insert(check.problems.end(), analysis.problems.begin(), analysis.problems.end());
  check.notes.insert(check.notes.end(), analysis.notes.begin(), analysis.notes.end());
  return check;
}

}  // namespace topomorph::storage
