// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of a blend record.
#include "storage/blend_record.h"

#include "core/common/byte_codec.h"
#include "core/common/errors.h"
#include "storage/blend_graph_codec.h"
#include "storage/native_graph.h"

namespace topomorph::storage {
namespace {

constexpr std::size_t kSlotBytes = 8;  // an op count
constexpr std::size_t kInBetweenBytes = 4 + 8 + 8 + 8;
enum ScoreFlags : std::uint8_t { GlobalCheckedBit = 1, GlobalRejectedBit = 2, GroupRejectedBit = 4, ContactRejectedBit = 8 };

}  // namespace

BlendRecord make_blend_record(std::uint32_t pair, const BlendPath& path) {
  BlendRecord r;
  r.pair = pair;
  r.path = static_cast<std::uint32_t>(path.index);
  r.seed = path.seed;
  r.ok = true;
  r.order = path.order;
  r.sampled = static_cast<std::uint32_t>(path.sampled);
  r.kept = static_cast<std::uint32_t>(path.kept);
  r.rejected_global = static_cast<std::uint32_t>(path.rejected_global);
  r.rejected_group = static_cast<std::uint32_t>(path.rejected_group);
  r.rejected_contact = static_cast<std::uint32_t>(path.rejected_contact);
  r.score = path.score;
  for (const InBetween& ib : path.inbetweens) {
    BlendInBetweenRecord b;
    b.index = static_cast<std::uint32_t>(ib.index);
    b.t = ib.t;
    b.graph = encode_blend_graph(ib.graph);
    b.local_t.assign(ib.local_t.begin(), ib.local_t.end());
    b.scores = ib.scores;
    b.descriptor = ib.descriptor;
    r.inbetweens.push_back(std::move(b));
  }
  return r;
}

BlendRecord failed_blend_record(std::uint32_t pair, std::uint32_t path, std::uint64_t seed, std::string error) {
  BlendRecord r;
  r.pair = pair;
  r.path = path;
  r.seed = seed;
  r.error = std::move(error);
  return r;
}

std::string encode_blend_record(const BlendRecord& r) {
  ByteWriter w;
  w.put(kBlendRecordFormat);
  w.put(r.pair);
  w.put(r.path);
  w.put(r.seed);
  w.put<std::uint8_t>(r.ok ? 1 : 0);
  w.put_bytes(r.error);
  for (std::uint32_t v : {r.sampled, r.kept, r.rejected_global, r.rejected_group, r.rejected_contact}) w.put(v);
  w.put(r.score);
  w.put<std::uint64_t>(r.order.slots.size());
  for (const auto& slot : r.order.slots) {
    w.put<std::uint64_t>(slot.size());
    for (BlendOpId op : slot) w.put(op.value);
  }
  w.put<std::uint64_t>(r.inbetweens.size());
  for (const BlendInBetweenRecord& b : r.inbetweens) {
    w.put(b.index);
    w.put(b.t);
    const PlausibilityScores& s = b.scores;
    w.put(s.global_symmetry);
    w.put(s.group_symmetry);
    w.put(s.contact);
    w.put(s.groups_checked);
    w.put(s.contacts_checked);
    w.put<std::uint8_t>((s.global_checked ? GlobalCheckedBit : 0) | (s.global_rejected ? GlobalRejectedBit : 0) |
                        (s.group_rejected ? GroupRejectedBit : 0) | (s.contact_rejected ? ContactRejectedBit : 0));
    w.put_bytes(b.graph);
    w.put<std::uint64_t>(b.local_t.size());
    for (double x : b.local_t) w.put(x);
    w.put<std::uint8_t>(b.descriptor ? 1 : 0);
    if (b.descriptor) {
      for (float x : b.descriptor->d2) w.put(x);
      for (float x : b.descriptor->spectrum) w.put(x);
    }
  }
  return w.take();
}

BlendRecord decode_blend_record(std::string_view bytes) {
  ByteReader rd(bytes, "blend record");
  const auto format = rd.get<std::uint8_t>();
  // Format 1 (topomorph before the graph codec) holds each graph as native JSON text: read by the
  // old path, the text parsed and encoded, so a run begun by an older topomorph resumes and
  // consolidates to the same bytes.
  if (format != kBlendRecordFormat && format != kBlendRecordFormatText)
    throw FormatError("blend record: format " + std::to_string(format) + ", this topomorph reads " +
                      std::to_string(kBlendRecordFormatText) + " and " + std::to_string(kBlendRecordFormat));
  BlendRecord r;
  r.pair = rd.get<std::uint32_t>();
  r.path = rd.get<std::uint32_t>();
  r.seed = rd.get<std::uint64_t>();
  r.ok = rd.get<std::uint8_t>() != 0;
  r.error = rd.get_bytes();
  for (std::uint32_t* v : {&r.sampled, &r.kept, &r.rejected_global, &r.rejected_group, &r.rejected_contact})
    *v = rd.get<std::uint32_t>();
  r.score = rd.get<double>();
  r.order.slots.resize(rd.get_count(kSlotBytes));
  for (auto& slot : r.order.slots) {
    slot.resize(rd.get_count(4));
    for (BlendOpId& op : slot) op = BlendOpId(rd.get<std::uint32_t>());
  }
  r.inbetweens.resize(rd.get_count(kInBetweenBytes));
  for (BlendInBetweenRecord& b : r.inbetweens) {
    b.index = rd.get<std::uint32_t>();
    b.t = rd.get<double>();
    PlausibilityScores& s = b.scores;
    s.global_symmetry = rd.get<double>();
    s.group_symmetry = rd.get<double>();
    s.contact = rd.get<double>();
    s.groups_checked = rd.get<std::uint32_t>();
    s.contacts_checked = rd.get<std::uint32_t>();
    const auto flags = rd.get<std::uint8_t>();
    s.global_checked = (flags & GlobalCheckedBit) != 0;
    s.global_rejected = (flags & GlobalRejectedBit) != 0;
    s.group_rejected = (flags & GroupRejectedBit) != 0;
    s.contact_rejected = (flags & ContactRejectedBit) != 0;
    b.graph = rd.get_bytes();
    const std::string graph_name = "blend record: in-between " + std::to_string(b.index) + " graph";
    if (format == kBlendRecordFormatText)
      b.graph = encode_blend_graph(parse_native_graph(b.graph, graph_name));
    else  // checked here, so a damaged graph is reported where its record is read (the batch file)
      check_blend_graph(b.graph, graph_name);
    b.local_t.resize(rd.get_count(8));
    for (double& x : b.local_t) x = rd.get<double>();
    if (rd.get<std::uint8_t>() != 0) {
      InBetweenDescriptor d;
      for (float& x : d.d2) x = rd.get<float>();
      for (float& x : d.spectrum) x = rd.get<float>();
      b.descriptor = d;
    }
  }
  rd.expect_done();
  return r;
}

BlendRecord decode_blend_record(std::string_view bytes, std::string_view source) {
  try {
    return decode_blend_record(bytes);
  } catch (const FormatError& e) {
    throw FormatError(std::string(source) + ": " + e.what());
  }
}

}  // namespace topomorph::storage
