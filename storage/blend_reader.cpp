// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reading blends.h5.
#include "storage/blend_reader.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5Dataset;
using detail::H5File;

namespace {

template <typename T>
std::vector<T> column(const H5File& f, const char* name, hid_t type, std::size_t expected) {
  std::vector<T> v = f.read_vector<T>(name, type);
  if (expected != static_cast<std::size_t>(-1) && v.size() != expected)
    throw StoreError(fmt::format("{}: {} has {} values, expected {}", f.path().string(), name, v.size(), expected));
  return v;
}

std::string text_at(const H5File& f, const char* name, std::uint64_t begin, std::uint64_t end) {
  std::string s(end - begin, '\0');
  if (end > begin) f.read_rows(name, H5T_NATIVE_UINT8, s.data(), begin, end - begin);
  return s;
}

/// Rows [first, first + count) of a 1-D dataset.
template <typename T>
std::vector<T> slice(const H5File& f, const char* name, hid_t type, std::uint64_t first, std::uint64_t count) {
  std::vector<T> v(count);
  if (count > 0) f.read_rows(name, type, v.data(), first, count);
  return v;
}

/// Fixed strings rows [first, first + count) (read whole: the string tables are per pair or per shape).
std::vector<std::string> strings_slice(const H5File& f, const char* name, std::uint64_t first, std::uint64_t count) {
  const std::vector<std::string> all = f.read_strings(name);
  if (first + count > all.size())
    throw StoreError(
        fmt::format("{}: {} has {} values, expected at least {}", f.path().string(), name, all.size(), first + count));
  return {all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(first + count)};
}

/// DIR/blends.h5, checked against the journal's last publish line, opened, format and version checked.
H5File open_verified(const fs::path& dir) {
  const fs::path file = dir / schema::kBlendsFile;
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw MissingInput(fmt::format(
        "{}: no {} (not a blend run, or its run has not finished; rerun `topomorph blend` or `topomorph blends` with --resume)",
        dir.string(), schema::kBlendsFile));
  const Journal journal = read_journal(dir / schema::kJournalFile);
  const JournalEntry* sealed = last_publish(journal, schema::kBlendsFile);
  if (sealed == nullptr)
    throw StoreError(file.string() + ": no publish line in the journal (written by a run that stopped while publishing it)");
  if (file_hash(file) != sealed->hash)
    throw StoreError(file.string() +
                     ": differs from its journaled hash (damaged or replaced); rerunning with --resume rebuilds it");
  H5File f = H5File::open_read(file);
  if (!f.has_attr("/", schema::kAttrFormat) || f.read_attr_string("/", schema::kAttrFormat) != schema::kBlendFormatName)
    throw StoreError(file.string() + ": not a topomorph blends file");
  if (const auto v = f.read_attr_u64("/", schema::kAttrVersion); v != static_cast<std::uint64_t>(schema::kBlendVersion))
    throw StoreError(fmt::format("{}: schema version {}, this topomorph reads {}", file.string(), v, schema::kBlendVersion));
  return f;
}

/// The pair table of an open blends file.
struct PairTable {
  std::vector<std::string> shapes;
  std::vector<std::uint32_t> source, target;
  std::vector<std::string> errors;
  [[nodiscard]] std::size_t size() const { return source.size(); }
  [[nodiscard]] const std::string& source_name(std::size_t q) const { return shapes[source[q]]; }
  [[nodiscard]] const std::string& target_name(std::size_t q) const { return shapes[target[q]]; }
};

PairTable read_pair_table(const H5File& f) {
  PairTable t;
  const auto pairs = static_cast<std::size_t>(f.read_attr_u64("/", schema::kAttrBlendPairCount));
  t.shapes = f.read_strings(schema::kBlendShapeNames);
  t.source = column<std::uint32_t>(f, schema::kBlendPairSource, H5T_NATIVE_UINT32, pairs);
  t.target = column<std::uint32_t>(f, schema::kBlendPairTarget, H5T_NATIVE_UINT32, pairs);
  t.errors = f.read_strings(schema::kBlendPairErrors);
  if (t.errors.size() != pairs) throw StoreError(f.path().string() + ": inconsistent pair tables");
  for (std::size_t q = 0; q < pairs; ++q)
    if (t.source[q] >= t.shapes.size() || t.target[q] >= t.shapes.size())
      throw StoreError(fmt::format("{}: pair {} names a shape out of range", f.path().string(), q));
  return t;
}

std::string pair_list(const PairTable& t, std::size_t limit) {
  std::string out;
  for (std::size_t q = 0; q < std::min(limit, t.size()); ++q)
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", t.source_name(q), t.target_name(q));
  if (t.size() > limit) out += fmt::format(", … ({} more)", t.size() - limit);
  return out;
}

}  // namespace

std::vector<BlendPairSummary> list_blend_pairs(const fs::path& dir) {
  const H5File f = open_verified(dir);
  const PairTable t = read_pair_table(f);
  const auto n = static_cast<std::uint32_t>(f.read_attr_u64("/", schema::kAttrPathCount));
  const auto status = column<std::uint8_t>(f, schema::kBlendPathStatus, H5T_NATIVE_UINT8, t.size() * n);
  const auto ib_offsets = column<std::uint64_t>(f, schema::kBlendPathInBetweenOffsets, H5T_NATIVE_UINT64, t.size() * n + 1);
  std::vector<BlendPairSummary> out;
  for (std::size_t q = 0; q < t.size(); ++q) {
    BlendPairSummary s;
    s.pair = static_cast<std::uint32_t>(q);
    s.source = t.source_name(q);
    s.target = t.target_name(q);
    s.paths = n;
    s.error = t.errors[q];
    for (std::size_t p = 0; p < n; ++p) {
      const std::uint8_t st = status[q * n + p];
      s.committed += st != schema::kBlendPathNotCommitted ? 1 : 0;
      s.failed += st == 1 ? 1 : 0;
    }
    s.kept = ib_offsets[(q + 1) * n] - ib_offsets[q * n];
    out.push_back(std::move(s));
  }
  return out;
}

BlendReader BlendReader::open(const fs::path& dir) { return open_pair(dir, nullptr, nullptr); }

BlendReader BlendReader::open(const fs::path& dir, const std::string& source, const std::string& target) {
  return open_pair(dir, &source, &target);
}

BlendReader BlendReader::open_pair(const fs::path& dir, const std::string* source, const std::string* target) {
  BlendReader r;
  r.file_ = dir / schema::kBlendsFile;
  const H5File f = open_verified(dir);
  const PairTable table = read_pair_table(f);
  r.pair_count_ = static_cast<std::uint32_t>(table.size());
  if (source == nullptr) {
    if (table.size() != 1)
      throw InvalidInput(fmt::format("{}: the blend run holds {} pairs ({}); name one (--pair SOURCE TARGET)", dir.string(),
                                     table.size(), pair_list(table, 8)));
    r.pair_ = 0;
  } else {
    std::size_t q = 0;
    while (q < table.size() && (table.source_name(q) != *source || table.target_name(q) != *target)) ++q;
    if (q == table.size()) {
      std::string hint;
      for (std::size_t k = 0; k < table.size(); ++k)
        if (table.source_name(k) == *target && table.target_name(k) == *source)
          hint = fmt::format("; it holds the reverse pair {} -> {}", *target, *source);
      throw NotFound(fmt::format("blend run {}: no pair {} -> {} (its {} pairs: {}){}", dir.string(), *source, *target,
                                 table.size(), pair_list(table, 8), hint));
    }
    r.pair_ = static_cast<std::uint32_t>(q);
  }
  const std::uint32_t q = r.pair_;
  r.pair_error_ = table.errors[q];
  r.source_name_ = table.source_name(q);
  r.target_name_ = table.target_name(q);
  r.seed_ = f.read_attr_u64("/", schema::kAttrSeed);
  r.inbetweens_per_path_ = static_cast<std::uint32_t>(f.read_attr_u64("/", schema::kAttrInBetweensPerPath));
  r.complete_ = f.read_attr_u64("/", schema::kAttrComplete) != 0;
  const auto n = static_cast<std::size_t>(f.read_attr_u64("/", schema::kAttrPathCount));
  const std::size_t pairs = table.size();

  const auto graph_offsets = column<std::uint64_t>(f, schema::kBlendGraphOffsets, H5T_NATIVE_UINT64, table.shapes.size() + 1);
  r.source_graph_begin_ = graph_offsets[table.source[q]];
  r.source_graph_end_ = graph_offsets[table.source[q] + 1];
  r.target_graph_begin_ = graph_offsets[table.target[q]];
  r.target_graph_end_ = graph_offsets[table.target[q] + 1];
  const auto corr_offsets = column<std::uint64_t>(f, schema::kBlendCorrespondenceOffsets, H5T_NATIVE_UINT64, pairs + 1);
  r.correspondence_begin_ = corr_offsets[q];
  r.correspondence_end_ = corr_offsets[q + 1];
  const auto node_offsets = column<std::uint64_t>(f, schema::kBlendPairNodeOffsets, H5T_NATIVE_UINT64, pairs + 1);
  r.node_names_ = strings_slice(f, schema::kBlendNodeNames, node_offsets[q], node_offsets[q + 1] - node_offsets[q]);
  const auto ranking_offsets = column<std::uint64_t>(f, schema::kBlendPairRankingOffsets, H5T_NATIVE_UINT64, pairs + 1);
  r.ranking_ = slice<std::uint32_t>(f, schema::kBlendRanking, H5T_NATIVE_UINT32, ranking_offsets[q],
                                    ranking_offsets[q + 1] - ranking_offsets[q]);

  const std::uint64_t first = q * n;
  const auto seed = slice<std::uint64_t>(f, schema::kBlendPathSeed, H5T_NATIVE_UINT64, first, n);
  const auto status = slice<std::uint8_t>(f, schema::kBlendPathStatus, H5T_NATIVE_UINT8, first, n);
  const auto score = slice<double>(f, schema::kBlendPathScore, H5T_NATIVE_DOUBLE, first, n);
  const auto rank = slice<std::uint32_t>(f, schema::kBlendPathRank, H5T_NATIVE_UINT32, first, n);
  const auto sampled = slice<std::uint32_t>(f, schema::kBlendPathSampled, H5T_NATIVE_UINT32, first, n);
  const auto kept = slice<std::uint32_t>(f, schema::kBlendPathKept, H5T_NATIVE_UINT32, first, n);
  const auto rg = slice<std::uint32_t>(f, schema::kBlendPathRejectedGlobal, H5T_NATIVE_UINT32, first, n);
  const auto rp = slice<std::uint32_t>(f, schema::kBlendPathRejectedGroup, H5T_NATIVE_UINT32, first, n);
  const auto rc = slice<std::uint32_t>(f, schema::kBlendPathRejectedContact, H5T_NATIVE_UINT32, first, n);
  const auto errors = strings_slice(f, schema::kBlendPathErrors, first, n);
  const auto slot_offsets = slice<std::uint64_t>(f, schema::kBlendPathSlotOffsets, H5T_NATIVE_UINT64, first, n + 1);
  const auto slot_op_offsets = slice<std::uint64_t>(f, schema::kBlendSlotOpOffsets, H5T_NATIVE_UINT64, slot_offsets.front(),
                                                    slot_offsets.back() - slot_offsets.front() + 1);
  const auto slot_ops = slice<std::uint32_t>(f, schema::kBlendSlotOps, H5T_NATIVE_UINT32, slot_op_offsets.front(),
                                             slot_op_offsets.back() - slot_op_offsets.front());
  auto ib_offsets = slice<std::uint64_t>(f, schema::kBlendPathInBetweenOffsets, H5T_NATIVE_UINT64, first, n + 1);
  for (std::size_t p = 0; p < n; ++p) {
    BlendPathInfo info;
    info.path = static_cast<std::uint32_t>(p);
    info.seed = seed[p];
    info.ok = status[p] == 0;
    info.error = errors[p];
    info.score = score[p];
    info.rank = rank[p];
    info.sampled = sampled[p];
    info.kept = kept[p];
    info.rejected_global = rg[p];
    info.rejected_group = rp[p];
    info.rejected_contact = rc[p];
    for (std::uint64_t s = slot_offsets[p]; s < slot_offsets[p + 1]; ++s) {
      std::vector<BlendOpId> slot;
      for (std::uint64_t k = slot_op_offsets[s - slot_offsets.front()]; k < slot_op_offsets[s - slot_offsets.front() + 1]; ++k)
        slot.emplace_back(slot_ops[k - slot_op_offsets.front()]);
      info.order.slots.push_back(std::move(slot));
    }
    r.paths_.push_back(std::move(info));
  }
  r.first_row_ = ib_offsets.front();
  for (std::uint64_t& o : ib_offsets) o -= r.first_row_;
  r.ib_offsets_ = std::move(ib_offsets);
  const std::uint64_t rows = r.ib_offsets_.back();
  const std::uint64_t b = r.first_row_;
  r.ib_path_ = slice<std::uint32_t>(f, schema::kBlendIbPath, H5T_NATIVE_UINT32, b, rows);
  r.ib_index_ = slice<std::uint32_t>(f, schema::kBlendIbIndex, H5T_NATIVE_UINT32, b, rows);
  r.ib_t_ = slice<double>(f, schema::kBlendIbT, H5T_NATIVE_DOUBLE, b, rows);
  r.deviations_.resize(rows * 3);
  if (rows > 0) {
    const auto all = f.dims(schema::kBlendIbDeviations);
    if (all.size() != 2 || all[1] != 3 || all[0] < b + rows) throw StoreError(r.file_.string() + ": bad deviations table");
    const H5Dataset ds = f.open_dataset(schema::kBlendIbDeviations);
    ds.read_matrix_rows(r.deviations_.data(), b, rows);
  }
  r.flags_ = slice<std::uint8_t>(f, schema::kBlendIbFlags, H5T_NATIVE_UINT8, b, rows);
  r.groups_checked_ = slice<std::uint32_t>(f, schema::kBlendIbGroupsChecked, H5T_NATIVE_UINT32, b, rows);
  r.contacts_checked_ = slice<std::uint32_t>(f, schema::kBlendIbContactsChecked, H5T_NATIVE_UINT32, b, rows);
  r.distinct_ = slice<std::uint8_t>(f, schema::kBlendIbDistinct, H5T_NATIVE_UINT8, b, rows);
  const auto local_t_offsets = column<std::uint64_t>(f, schema::kBlendPairLocalTOffsets, H5T_NATIVE_UINT64, pairs + 1);
  if (local_t_offsets[q + 1] - local_t_offsets[q] != rows * r.node_names_.size())
    throw StoreError(fmt::format("{}: pair {} has {} local times for {} in-betweens of {} nodes", r.file_.string(), q,
                                 local_t_offsets[q + 1] - local_t_offsets[q], rows, r.node_names_.size()));
  r.local_t_ = slice<double>(f, schema::kBlendIbLocalT, H5T_NATIVE_DOUBLE, local_t_offsets[q], rows * r.node_names_.size());
  r.graph_offsets_ = slice<std::uint64_t>(f, schema::kBlendIbGraphOffsets, H5T_NATIVE_UINT64, b, rows + 1);
  for (std::size_t i = 0; i < rows; ++i)
    if (r.ib_path_[i] >= n || (i > 0 && r.ib_path_[i] < r.ib_path_[i - 1]))
      throw StoreError(fmt::format("{}: pair {} in-between rows out of order", r.file_.string(), q));
  return r;
}

void BlendReader::check_pair(const std::string& source, const std::string& target) const {
  if (source != source_name_ || target != target_name_)
    throw NotFound(fmt::format("{}: holds the blend {} -> {}, not {} -> {}", file_.parent_path().string(), source_name_,
                               target_name_, source, target));
}

BlendInBetweenInfo BlendReader::info_at(std::uint64_t row) const {
  BlendInBetweenInfo b;
  b.path = ib_path_[row];
  b.index = ib_index_[row];
  b.t = ib_t_[row];
  b.scores.global_symmetry = deviations_[3 * row];
  b.scores.group_symmetry = deviations_[3 * row + 1];
  b.scores.contact = deviations_[3 * row + 2];
  b.scores.groups_checked = groups_checked_[row];
  b.scores.contacts_checked = contacts_checked_[row];
  b.scores.global_checked = (flags_[row] & 1) != 0;
  b.scores.global_rejected = (flags_[row] & 2) != 0;
  b.scores.group_rejected = (flags_[row] & 4) != 0;
  b.scores.contact_rejected = (flags_[row] & 8) != 0;
  b.distinct = distinct_[row] != 0;
  const std::size_t nodes = node_names_.size();
  b.local_t.assign(local_t_.begin() + static_cast<std::ptrdiff_t>(row * nodes),
                   local_t_.begin() + static_cast<std::ptrdiff_t>((row + 1) * nodes));
  return b;
}

std::vector<BlendInBetweenInfo> BlendReader::inbetweens(std::uint32_t path) const {
  if (path >= paths_.size())
    throw NotFound(fmt::format("{}: pair {} -> {} has no path {} (its paths are 0 to {})", file_.string(), source_name_,
                               target_name_, path, paths_.size() - 1));
  std::vector<BlendInBetweenInfo> out;
  for (std::uint64_t row = ib_offsets_[path]; row < ib_offsets_[path + 1]; ++row) out.push_back(info_at(row));
  return out;
}

std::vector<BlendInBetweenInfo> BlendReader::distinct() const {
  std::vector<BlendInBetweenInfo> out;
  for (std::uint64_t row = 0; row < distinct_.size(); ++row)
    if (distinct_[row] != 0) out.push_back(info_at(row));
  return out;
}

std::uint64_t BlendReader::row_of(std::uint32_t path, std::uint32_t index) const {
  if (path >= paths_.size())
    throw NotFound(fmt::format("{}: pair {} -> {} has no path {} (its paths are 0 to {})", file_.string(), source_name_,
                               target_name_, path, paths_.size() - 1));
  const auto begin = ib_index_.begin() + static_cast<std::ptrdiff_t>(ib_offsets_[path]);
  const auto end = ib_index_.begin() + static_cast<std::ptrdiff_t>(ib_offsets_[path + 1]);
  const auto it = std::lower_bound(begin, end, index);
  if (it == end || *it != index) {
    std::string kept;
    for (auto k = begin; k != end; ++k) kept += (kept.empty() ? "" : ", ") + std::to_string(*k);
    throw NotFound(fmt::format("{}: pair {} -> {}, path {} has no in-between {} ({} of {} kept{}{})", file_.string(),
                               source_name_, target_name_, path, index, end - begin, inbetweens_per_path_,
                               kept.empty() ? "" : ": ", kept));
  }
  return static_cast<std::uint64_t>(it - ib_index_.begin());  // a row of the pair (relative to first_row_)
}

BlendInBetweenInfo BlendReader::inbetween_info(std::uint32_t path, std::uint32_t index) const {
  return info_at(row_of(path, index));
}

StructureGraph BlendReader::read_inbetween(std::uint32_t path, std::uint32_t index) const {
  const std::uint64_t row = row_of(path, index);
  const H5File f = H5File::open_read(file_);
  const std::string text = text_at(f, schema::kBlendIbGraphs, graph_offsets_[row], graph_offsets_[row + 1]);
  return parse_native_graph(text, fmt::format("{} path {} in-between {}", file_.string(), path, index));
}

std::string BlendReader::correspondence_json() const {
  const H5File f = H5File::open_read(file_);
  return text_at(f, schema::kBlendCorrespondences, correspondence_begin_, correspondence_end_);
}

StructureGraph BlendReader::read_source() const {
  const H5File f = H5File::open_read(file_);
  return parse_native_graph(text_at(f, schema::kBlendGraphs, source_graph_begin_, source_graph_end_), source_name_);
}

StructureGraph BlendReader::read_target() const {
  const H5File f = H5File::open_read(file_);
  return parse_native_graph(text_at(f, schema::kBlendGraphs, target_graph_begin_, target_graph_end_), target_name_);
}

}  // namespace topomorph::storage
