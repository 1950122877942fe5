// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the writer of an all-pairs run — manifest checks, commits, consolidation.
#include "storage/allpairs_store.h"

#include <fmt/format.h>

#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/hdf5_library.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5File;
using nlohmann::json;

namespace {

schema::ErrorRow error_row(std::uint64_t row, const std::string& message) {
  schema::ErrorRow e;
  std::memset(e.message, 0, sizeof e.message);
  e.pair_row = row;
  std::memcpy(e.message, message.data(), std::min(message.size(), sizeof e.message - 1));
  return e;
}

schema::PairRow pair_row(const PairRecord& r) {
  schema::PairRow row;
  row.source = r.source;
  row.target = r.target;
  row.status = static_cast<std::uint8_t>(r.ok ? schema::PairStatus::Ok : schema::PairStatus::Failed);
  row.reversed = r.reversed ? 1 : 0;
  row.target_turns = r.target_turns;
  row.energy = r.energy;
  row.energy_forward = r.energy_forward;
  row.energy_backward = r.energy_backward;
  row.deformation = r.deformation;
  row.connectivity = r.connectivity;
  row.split = r.split;
  row.part_pair_count = static_cast<std::uint32_t>(r.part_pairs.size());
  row.unmatched_count = static_cast<std::uint32_t>(r.unmatched.size());
  return row;
}

/// The record of canonical pair `task`, decoded and checked against its task id.
PairRecord decode_checked(std::uint64_t task, std::string_view bytes, std::uint64_t n) {
  PairRecord r = decode_pair_record(bytes);
  const auto [i, j] = pair_at(task, n);
  if (r.source != i || r.target != j)
    throw StoreError(fmt::format("record of task {} is pair ({}, {}), expected ({}, {})", task, r.source, r.target, i, j));
  return r;
}

}  // namespace

AllPairsStore AllPairsStore::open(const fs::path& dir, AllPairsManifest manifest, bool resume) {
  AllPairsStore store;
  std::error_code ec;
  const bool exists = fs::exists(dir / schema::kManifestFile, ec);
  if (!exists) {
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw CannotCreate(dir.string() + ": exists and is not a folder");
    if (fs::exists(dir, ec) && !is_empty_dir(dir))
      throw StoreError(dir.string() + ": folder is not empty and is not a topomorph result store; choose another --out");
    fs::create_directories(dir / schema::kBatchDir, ec);
    if (ec) throw CannotCreate(dir.string() + ": cannot create store folder (" + ec.message() + ")");
    write_file_atomically(dir / schema::kManifestFile, format_allpairs_manifest(manifest));
  } else {
    const AllPairsManifest old = read_allpairs_manifest(dir);
    if (old.fingerprint() != manifest.fingerprint())
      throw StoreError(
          fmt::format("{}: refusing to mix runs: the store holds another collection ({}) but this run has {}; "
                      "use a new --out folder",
                      dir.string(), old.description(), manifest.description()));
    if (old.method != manifest.method || old.seed != manifest.seed)
      throw StoreError(
          fmt::format("{}: refusing to mix runs: the store was computed with method {} and seed {}, this run asks for "
                      "method {} and seed {}; use a new --out folder",
                      dir.string(), old.method, old.seed, manifest.method, manifest.seed));
    if (const std::string why = parameter_mismatch("store " + dir.string(), old.parameters, manifest.parameters); !why.empty())
      throw StoreError(
          fmt::format("refusing to mix runs: {}; use a new --out folder, or rerun with the store's "
                      "parameters (`topomorph --json store info {}` lists them)",
                      why, dir.string()));
    if (!resume)
      throw StoreError(dir.string() +
                       ": already holds this run; pass --resume to continue it (committed pairs are skipped), "
                       "or choose another --out folder");
    // The store's record stays as first written (same names and graphs; paths and skipped files
    // as the first run saw them), so a resume from a moved collection changes no byte.
    manifest = old;
  }
  store.manifest_ = std::move(manifest);
  store.log_.emplace(BatchLog::open(dir, {schema::kRunAllPairs, store.manifest_.run_fingerprint(), 0},
                                    pair_count(store.manifest_.shapes.size())));
  return store;
}

void AllPairsStore::commit(std::vector<TaskRecord> records) { log_->commit(std::move(records)); }

void AllPairsStore::commit_records(const std::vector<PairRecord>& records) {
  const std::uint64_t n = manifest_.shapes.size();
  std::vector<TaskRecord> tasks;
  for (const PairRecord& r : records) {
    TOPOMORPH_CHECK(r.source < r.target && r.target < n, fmt::format("pair ({}, {}) out of range", r.source, r.target));
    tasks.push_back({pair_index(r.source, r.target, n), encode_pair_record(r), 0.0});
  }
  log_->commit(std::move(tasks));
}

void AllPairsStore::consolidate(const RunTiming& timing, std::size_t window_pairs) const {
  const std::uint64_t n = manifest_.shapes.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // Pass 1: every record once → matrices, table sizes, row offsets.
  std::vector<double> distance(n * n, nan), directed(n * n, nan);
  for (std::uint64_t i = 0; i < n; ++i) distance[i * n + i] = directed[i * n + i] = 0.0;
  std::vector<std::uint64_t> row_offsets(n + 1, 0);
  std::uint64_t pairs = 0, part_pair_total = 0, unmatched_total = 0, error_total = 0;
  log_->for_each_in_task_order(window_pairs, [&](std::uint64_t task, std::string_view bytes, double) {
    const PairRecord r = decode_checked(task, bytes, n);
    ++pairs;
    ++row_offsets[r.source + 1];
    part_pair_total += r.part_pairs.size();
    unmatched_total += r.unmatched.size();
    if (!r.ok) {
      ++error_total;
      return;
    }
    distance[r.source * n + r.target] = distance[r.target * n + r.source] = r.energy;
    directed[r.source * n + r.target] = r.energy_forward;
    directed[r.target * n + r.source] = r.energy_backward;
  });
  for (std::uint64_t i = 0; i < n; ++i) row_offsets[i + 1] += row_offsets[i];

  const fs::path tmp = temporary_path(dir() / schema::kResultsFile);
  const fs::path timing_tmp = temporary_path(dir() / schema::kTimingFile);
  try {
    H5File f = H5File::create(tmp);
    f.attr_string("/", schema::kAttrFormat, schema::kFormatName);
    f.attr_u64("/", schema::kAttrVersion, schema::kVersion);
    f.attr_string("/", schema::kAttrFingerprint, manifest_.fingerprint());
    f.attr_string("/", schema::kAttrMethod, manifest_.method);
    f.attr_u64("/", schema::kAttrSeed, manifest_.seed);
    f.attr_u64("/", schema::kAttrShapeCount, n);
    f.attr_u64("/", schema::kAttrPairCount, pair_count(n));
    f.attr_u64("/", schema::kAttrPairsCommitted, pairs);
    f.attr_u64("/", schema::kAttrComplete, pairs == pair_count(n) ? 1 : 0);
    f.attr_string("/", schema::kAttrParameters,
                  json({{"method", manifest_.method},
                        {"seed", manifest_.seed},
                        {schema::kManifestParameters, parameter_lines(manifest_.parameters)}})
                      .dump());
    f.attr_string("/", schema::kAttrToolVersion, manifest_.tool_version);
    f.attr_string("/", schema::kAttrHdf5Version, hdf5_version());

    f.create_group(schema::kShapesGroup);
    std::vector<std::string> names, paths;
    std::vector<std::uint32_t> parts;
    std::string graphs;
    std::vector<std::uint64_t> graph_offsets{0};
    for (const StoreShape& s : manifest_.shapes) {
      names.push_back(s.name);
      paths.push_back(s.source_path);
      parts.push_back(s.part_count);
      graphs += s.graph_json;
      graph_offsets.push_back(graphs.size());
    }
    f.write_strings(schema::kShapeNames, names);
    f.write_strings(schema::kShapePaths, paths);
    f.write_array(schema::kShapePartCounts, H5T_NATIVE_UINT32, parts.data(), parts.size(), sizeof(std::uint32_t));
    f.write_array(schema::kShapeGraphBytes, H5T_NATIVE_UINT8, graphs.data(), graphs.size(), 1);
    f.write_array(schema::kShapeGraphOffsets, H5T_NATIVE_UINT64, graph_offsets.data(), graph_offsets.size(),
                  sizeof(std::uint64_t));

    f.create_group(schema::kSkippedGroup);
    std::vector<std::string> skipped_paths, skipped_reasons;
    for (const SkippedShape& s : manifest_.skipped) {
      skipped_paths.push_back(s.path);
      skipped_reasons.push_back(s.reason);
    }
    f.write_strings(schema::kSkippedPaths, skipped_paths);
    f.write_strings(schema::kSkippedReasons, skipped_reasons);

    f.create_group(schema::kMatricesGroup);
    f.write_matrix(schema::kDirectedEnergy, directed.data(), n, n);
    f.write_matrix(schema::kDistance, distance.data(), n, n);
    distance = {};
    directed = {};

    // Pass 2: the tables in canonical pair order, each compressed chunk written once.
    f.create_group(schema::kCorrGroup);
    const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type(),
               et = detail::error_row_type();
    H5File t = H5File::create(timing_tmp);
    {
      detail::RowWriter pair_rows(f, schema::kCorrPairs, pt.get(), pairs, sizeof(schema::PairRow));
      detail::RowWriter part_pairs(f, schema::kCorrPartPairs, ppt.get(), part_pair_total, sizeof(schema::PartPairRow));
      detail::RowWriter unmatched(f, schema::kCorrUnmatched, ut.get(), unmatched_total, sizeof(schema::UnmatchedRow));
      detail::RowWriter errors(f, schema::kCorrErrors, et.get(), error_total, sizeof(schema::ErrorRow));
      detail::RowWriter seconds(t, schema::kTimingSeconds, H5T_NATIVE_DOUBLE, pairs, sizeof(double));
      std::uint64_t pp = 0, um = 0, out_row = 0;
      log_->for_each_in_task_order(window_pairs, [&](std::uint64_t task, std::string_view bytes, double sec) {
        const PairRecord r = decode_checked(task, bytes, n);
        schema::PairRow row = pair_row(r);
        row.part_pair_begin = pp;
        row.unmatched_begin = um;
        pp += row.part_pair_count;
        um += row.unmatched_count;
        for (const schema::PartPairRow& p : r.part_pairs) part_pairs.push(&p);
        for (const schema::UnmatchedRow& u : r.unmatched) unmatched.push(&u);
        if (!r.ok) {
          const schema::ErrorRow e = error_row(out_row, r.error.empty() ? "(no message)" : r.error);
          errors.push(&e);
        }
        pair_rows.push(&row);
        seconds.push(&sec);
        ++out_row;
      });
      pair_rows.finish();
      part_pairs.finish();
      unmatched.finish();
      errors.finish();
      seconds.finish();
    }
    f.write_array(schema::kCorrRowOffsets, H5T_NATIVE_UINT64, row_offsets.data(), row_offsets.size(), sizeof(std::uint64_t));
    f.close();
    t.attr_f64("/", schema::kAttrWallSeconds, timing.wall_seconds);
    t.attr_u64("/", schema::kAttrRanks, timing.ranks);
    t.attr_u64("/", schema::kAttrThreads, timing.threads_per_rank);
    t.close();
  } catch (const Error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::remove(timing_tmp, ec);
    throw IoError(std::string("cannot write consolidated results: ") + e.what());
  }
  log_->publish(tmp, schema::kResultsFile);
  log_->publish(timing_tmp, schema::kTimingFile);
}

}  // namespace topomorph::storage
