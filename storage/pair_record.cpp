// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of an all-pairs record.
#include "storage/pair_record.h"

#include <algorithm>
#include <cmath>

#include "core/common/byte_codec.h"
#include "core/common/errors.h"

namespace topomorph::storage {
namespace {

constexpr std::uint8_t kPairRecordFormat = 2;  ///< follows schema::kVersion of the rows it carries
constexpr std::size_t kPartPairBytes = 4 + 4 + 4 + 1 + 1 + 1 + 2;
constexpr std::size_t kUnmatchedBytes = 1 + 4;

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace

bool PairRecord::operator==(const PairRecord& o) const {
  auto same_rows = [](const auto& a, const auto& b, auto eq) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!eq(a[i], b[i])) return false;
    return true;
  };
  return source == o.source && target == o.target && ok == o.ok && error == o.error && reversed == o.reversed &&
         target_turns == o.target_turns && same(energy, o.energy) && same(energy_forward, o.energy_forward) &&
         same(energy_backward, o.energy_backward) && same(deformation, o.deformation) && same(connectivity, o.connectivity) &&
         same(split, o.split) &&
         same_rows(part_pairs, o.part_pairs,
                   [](const schema::PartPairRow& a, const schema::PartPairRow& b) {
                     return a.match == b.match && a.source_part == b.source_part && a.target_part == b.target_part &&
                            a.kind == b.kind && a.origin == b.origin && a.split == b.split && a.piece == b.piece;
                   }) &&
         same_rows(unmatched, o.unmatched, [](const schema::UnmatchedRow& a, const schema::UnmatchedRow& b) {
           return a.side == b.side && a.part == b.part;
         });
}

std::string encode_pair_record(const PairRecord& r) {
  ByteWriter w;
  w.put(kPairRecordFormat);
  w.put(r.source);
  w.put(r.target);
  w.put<std::uint8_t>(r.ok ? 1 : 0);
  w.put<std::uint8_t>(r.reversed ? 1 : 0);
  w.put(r.target_turns);
  for (double d : {r.energy, r.energy_forward, r.energy_backward, r.deformation, r.connectivity, r.split}) w.put(d);
  w.put_bytes(r.error);
  w.put<std::uint64_t>(r.part_pairs.size());
  for (const schema::PartPairRow& p : r.part_pairs) {
    w.put(p.match);
    w.put(p.source_part);
    w.put(p.target_part);
    w.put(p.kind);
    w.put(p.origin);
    w.put(p.split);
    w.put(p.piece);
  }
  w.put<std::uint64_t>(r.unmatched.size());
  for (const schema::UnmatchedRow& u : r.unmatched) {
    w.put(u.side);
    w.put(u.part);
  }
  return w.take();
}

PairRecord decode_pair_record(std::string_view bytes) {
  ByteReader rd(bytes, "pair record");
  const auto format = rd.get<std::uint8_t>();
  if (format != kPairRecordFormat)
    throw FormatError("pair record: format " + std::to_string(format) + ", this topomorph reads " +
                      std::to_string(kPairRecordFormat));
  PairRecord r;
  r.source = rd.get<std::uint32_t>();
  r.target = rd.get<std::uint32_t>();
  r.ok = rd.get<std::uint8_t>() != 0;
  r.reversed = rd.get<std::uint8_t>() != 0;
  r.target_turns = rd.get<std::uint8_t>();
  for (double* d : {&r.energy, &r.energy_forward, &r.energy_backward, &r.deformation, &r.connectivity, &r.split})
    *d = rd.get<double>();
  r.error = rd.get_bytes();
  r.part_pairs.resize(rd.get_count(kPartPairBytes));
  for (schema::PartPairRow& p : r.part_pairs) {
    p.match = rd.get<std::uint32_t>();
    p.source_part = rd.get<std::uint32_t>();
    p.target_part = rd.get<std::uint32_t>();
    p.kind = rd.get<std::uint8_t>();
    p.origin = rd.get<std::uint8_t>();
    p.split = rd.get<std::uint8_t>();
    p.piece = rd.get<std::uint16_t>();
  }
  r.unmatched.resize(rd.get_count(kUnmatchedBytes));
  for (schema::UnmatchedRow& u : r.unmatched) {
    u.side = rd.get<std::uint8_t>();
    u.part = rd.get<std::uint32_t>();
  }
  rd.expect_done();
  return r;
}

std::vector<PartPair> correspondence_pairs(const PairRecord& record) {
  std::vector<PartPair> out;
  out.reserve(record.part_pairs.size());
  for (const schema::PartPairRow& row : record.part_pairs)
    if (row.source_part != schema::kNoPart && row.target_part != schema::kNoPart)
      out.emplace_back(PartId(row.source_part), PartId(row.target_part));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

PairRecord failed_pair_record(std::uint32_t source, std::uint32_t target, std::string error) {
  PairRecord r;
  r.source = source;
  r.target = target;
  r.ok = false;
  r.error = std::move(error);
  return r;
}

}  // namespace topomorph::storage
