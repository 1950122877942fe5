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
using detail::H5File;

namespace {

template <typename T>
std::vector<T> column(const H5File& f, const char* name, hid_t type, std::size_t expected) {
  std::vector<T> v = f.read_vector<T>(name, type);
  if (expected != static_cast<std::size_t>(-1) && v.size() != expected)
    throw StoreError(fmt::format("{}: {} has {} values, expected {}", f.path().string(), name, v.size(), expected));
  return v;
}
constexpr std::size_t kAny = static_cast<std::size_t>(-1);

std::string text_at(const H5File& f, const char* name, std::uint64_t begin, std::uint64_t end) {
  std::string s(end - begin, '\0');
  if (end > begin) f.read_rows(name, H5T_NATIVE_UINT8, s.data(), begin, end - begin);
  return s;
}

}  // namespace

BlendReader BlendReader::open(const fs::path& dir) {
  BlendReader r;
  r.file_ = dir / schema::kBlendsFile;
  std::error_code ec;
  if (!fs::exists(r.file_, ec))
    throw MissingInput(
        fmt::format("{}: no {} (not a blend run, or its run has not finished; rerun `topomorph blend` with --resume)",
                    dir.string(), schema::kBlendsFile));
  const Journal journal = read_journal(dir / schema::kJournalFile);
  const JournalEntry* sealed = last_publish(journal, schema::kBlendsFile);
  if (sealed == nullptr)
    throw StoreError(r.file_.string() + ": no publish line in the journal (written by a run that stopped while publishing it)");
  if (file_hash(r.file_) != sealed->hash)
    throw StoreError(r.file_.string() + ": differs from its journaled hash (damaged or replaced); `blend --resume` rebuilds it");
  const H5File f = H5File::open_read(r.file_);
  if (!f.has_attr("/", schema::kAttrFormat) || f.read_attr_string("/", schema::kAttrFormat) != schema::kBlendFormatName)
    throw StoreError(r.file_.string() + ": not a topomorph blends file");
  if (const auto v = f.read_attr_u64("/", schema::kAttrVersion); v != static_cast<std::uint64_t>(schema::kBlendVersion))
    throw StoreError(fmt::format("{}: schema version {}, this topomorph reads {}", r.file_.string(), v, schema::kBlendVersion));
  r.source_name_ = f.read_attr_string("/", schema::kAttrSourceName);
  r.target_name_ = f.read_attr_string("/", schema::kAttrTargetName);
  r.seed_ = f.read_attr_u64("/", schema::kAttrSeed);
  r.inbetweens_per_path_ = static_cast<std::uint32_t>(f.read_attr_u64("/", schema::kAttrInBetweensPerPath));
  r.complete_ = f.read_attr_u64("/", schema::kAttrComplete) != 0;
  const auto n = static_cast<std::size_t>(f.read_attr_u64("/", schema::kAttrPathCount));
  r.node_names_ = f.read_strings(schema::kBlendNodeNames);

  const auto seed = column<std::uint64_t>(f, schema::kBlendPathSeed, H5T_NATIVE_UINT64, n);
  const auto status = column<std::uint8_t>(f, schema::kBlendPathStatus, H5T_NATIVE_UINT8, n);
  const auto score = column<double>(f, schema::kBlendPathScore, H5T_NATIVE_DOUBLE, n);
  const auto rank = column<std::uint32_t>(f, schema::kBlendPathRank, H5T_NATIVE_UINT32, n);
  const auto sampled = column<std::uint32_t>(f, schema::kBlendPathSampled, H5T_NATIVE_UINT32, n);
  const auto kept = column<std::uint32_t>(f, schema::kBlendPathKept, H5T_NATIVE_UINT32, n);
  const auto rg = column<std::uint32_t>(f, schema::kBlendPathRejectedGlobal, H5T_NATIVE_UINT32, n);
  const auto rp = column<std::uint32_t>(f, schema::kBlendPathRejectedGroup, H5T_NATIVE_UINT32, n);
  const auto rc = column<std::uint32_t>(f, schema::kBlendPathRejectedContact, H5T_NATIVE_UINT32, n);
  const auto errors = f.read_strings(schema::kBlendPathErrors);
  const auto slot_offsets = column<std::uint64_t>(f, schema::kBlendPathSlotOffsets, H5T_NATIVE_UINT64, n + 1);
  const auto slot_op_offsets = column<std::uint64_t>(f, schema::kBlendSlotOpOffsets, H5T_NATIVE_UINT64, kAny);
  const auto slot_ops = column<std::uint32_t>(f, schema::kBlendSlotOps, H5T_NATIVE_UINT32, kAny);
  r.ranking_ = column<std::uint32_t>(f, schema::kBlendRanking, H5T_NATIVE_UINT32, kAny);
  r.ib_offsets_ = column<std::uint64_t>(f, schema::kBlendPathInBetweenOffsets, H5T_NATIVE_UINT64, n + 1);
  if (errors.size() != n || slot_offsets.back() + 1 != slot_op_offsets.size() || slot_op_offsets.back() != slot_ops.size())
    throw StoreError(r.file_.string() + ": inconsistent path tables");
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
      for (std::uint64_t k = slot_op_offsets[s]; k < slot_op_offsets[s + 1]; ++k) slot.emplace_back(slot_ops[k]);
      info.order.slots.push_back(std::move(slot));
    }
    r.paths_.push_back(std::move(info));
  }
  const std::size_t rows = r.ib_offsets_.back();
  r.ib_path_ = column<std::uint32_t>(f, schema::kBlendIbPath, H5T_NATIVE_UINT32, rows);
  r.ib_index_ = column<std::uint32_t>(f, schema::kBlendIbIndex, H5T_NATIVE_UINT32, rows);
  r.ib_t_ = column<double>(f, schema::kBlendIbT, H5T_NATIVE_DOUBLE, rows);
  r.deviations_ = column<double>(f, schema::kBlendIbDeviations, H5T_NATIVE_DOUBLE, rows * 3);
  r.flags_ = column<std::uint8_t>(f, schema::kBlendIbFlags, H5T_NATIVE_UINT8, rows);
  r.groups_checked_ = column<std::uint32_t>(f, schema::kBlendIbGroupsChecked, H5T_NATIVE_UINT32, rows);
  r.contacts_checked_ = column<std::uint32_t>(f, schema::kBlendIbContactsChecked, H5T_NATIVE_UINT32, rows);
  r.distinct_ = column<std::uint8_t>(f, schema::kBlendIbDistinct, H5T_NATIVE_UINT8, rows);
  r.local_t_ = column<double>(f, schema::kBlendIbLocalT, H5T_NATIVE_DOUBLE, rows * r.node_names_.size());
  r.graph_offsets_ = column<std::uint64_t>(f, schema::kBlendIbGraphOffsets, H5T_NATIVE_UINT64, rows + 1);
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
    throw NotFound(fmt::format("{}: no path {} (the run has paths 0 to {})", file_.string(), path, paths_.size() - 1));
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
    throw NotFound(fmt::format("{}: no path {} (the run has paths 0 to {})", file_.string(), path, paths_.size() - 1));
  const auto begin = ib_index_.begin() + static_cast<std::ptrdiff_t>(ib_offsets_[path]);
  const auto end = ib_index_.begin() + static_cast<std::ptrdiff_t>(ib_offsets_[path + 1]);
  const auto it = std::lower_bound(begin, end, index);
  if (it == end || *it != index) {
    std::string kept;
    for (auto k = begin; k != end; ++k) kept += (kept.empty() ? "" : ", ") + std::to_string(*k);
    throw NotFound(fmt::format("{}: path {} has no in-between {} ({} of {} kept{}{})", file_.string(), path, index, end - begin,
                               inbetweens_per_path_, kept.empty() ? "" : ": ", kept));
  }
  return static_cast<std::uint64_t>(it - ib_index_.begin());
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

StructureGraph BlendReader::read_source() const {
  const H5File f = H5File::open_read(file_);
  const auto bytes = f.read_vector<std::uint8_t>(schema::kBlendSourceGraph, H5T_NATIVE_UINT8);
  return parse_native_graph(std::string(bytes.begin(), bytes.end()), source_name_);
}

StructureGraph BlendReader::read_target() const {
  const H5File f = H5File::open_read(file_);
  const auto bytes = f.read_vector<std::uint8_t>(schema::kBlendTargetGraph, H5T_NATIVE_UINT8);
  return parse_native_graph(std::string(bytes.begin(), bytes.end()), target_name_);
}

}  // namespace topomorph::storage
