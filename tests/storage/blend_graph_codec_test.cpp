// SPDX-License-Identifier: GPL-3.0-or-later
// The compact bytes of an in-between graph: exact round trip, the native text written from them
// byte for byte as format_native_graph writes it, typed errors for damaged bytes, and the record
// format that carries them (an older record or a damaged one is refused naming its batch file).
#include "storage/blend_graph_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/blend/sample_blend_paths.h"
#include "core/common/byte_codec.h"
#include "core/common/errors.h"
#include "core/common/rng.h"
#include "core/synthetic/collection.h"
#include "storage/blend_record.h"
#include "storage/blend_store.h"
#include "storage/native_graph.h"
#include "tests/support/graph_builders.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;

/// Every shape of a small generated collection (all five categories, curves and sheets, contacts
/// and groups), on a seed no heuristic was tuned on.
std::vector<StructureGraph> collection_graphs() {
  CollectionSpec spec;
  spec.count = 2;
  spec.seed = 4711;
  std::vector<StructureGraph> out;
  for (CollectionShape& s : generate_collection(spec)) out.push_back(std::move(s.shape.graph));
  return out;
}

/// In-betweens of the chair → table blend (relinked contacts, cut and grown parts).
std::vector<StructureGraph> inbetween_graphs() {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const auto plan = prepare_blend(chair, table, testing::chair_to_table_correspondence(chair, table));
  BlendOptions options{.paths = 3, .inbetweens = 8, .distinct = 2};
  options.filter = false;
  std::vector<StructureGraph> out;
  for (std::size_t p = 0; p < 3; ++p)
    for (InBetween& ib : blend_path(*plan, p, path_seed(5, p), options).inbetweens) out.push_back(std::move(ib.graph));
  return out;
}

/// A graph with numbers and names that stress the text: signed zeros, subnormals, huge and tiny
/// magnitudes, whole numbers, a non-finite value, escapes and UTF-8 in names, a mesh path, an
/// empty-named contact, a negative group order.
StructureGraph awkward_graph() {
  StructureGraph g = testing::simple_chair();
  g.name = "odd \"name\"\\ with\ttab, line\nand é ü 形 \x01";
  Part& p = g.parts[PartId(0)];
  auto& c = p.controls();
  const double values[] = {-0.0,
                           0.0,
                           5e-324,
                           2.2250738585072014e-308,
                           1.7976931348623157e308,
                           -1e-5,
                           1e-4,
                           123456789012345678.0,
                           1e15,
                           1e16,
                           3.0,
                           -2.5,
                           0.1,
                           1.0 / 3.0,
                           std::numeric_limits<double>::quiet_NaN()};
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = Vec3(values[i % 15], values[(i + 4) % 15], values[(i + 9) % 15]);
  p.mesh_path = "meshes/seat \"1\".obj";
  g.parts[PartId(1)].name = "Leg/Front\\Left \"x\" ñ";
  if (!g.contacts.empty()) g.contacts[ContactId(0)].name = "";
  SymmetryGroup s;
  s.members = {PartId(1), PartId(2)};
  s.kind = SymmetryKind::Rotation;
  s.generator.order = -3;
  s.generator.axis = Vec3(0.0, -0.0, 1e-300);
  g.groups.push_back(s);
  return g;
}

/// Random doubles of every magnitude (bit patterns, so every exponent and mantissa shows up).
StructureGraph random_number_graph(std::uint64_t seed) {
  StructureGraph g = testing::simple_table();
  Rng rng(seed);
  for (Part& p : g.parts)
    for (Vec3& c : p.controls())
      for (int k = 0; k < 3; ++k) {
        double x = 0;
        do {
          const std::uint64_t bits = rng.next();
          std::memcpy(&x, &bits, sizeof x);
        } while (!std::isfinite(x));
        c[k] = x;
      }
  return g;
}

void expect_same_graph(const StructureGraph& a, const StructureGraph& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const Part &pa = a.parts.raw()[i], &pb = b.parts.raw()[i];
    EXPECT_EQ(pa.name, pb.name);
    EXPECT_EQ(pa.kind(), pb.kind());
    EXPECT_EQ(pa.mesh_path, pb.mesh_path);
    if (!pa.is_curve()) {
      EXPECT_EQ(pa.sheet().count_u(), pb.sheet().count_u());
      EXPECT_EQ(pa.sheet().count_v(), pb.sheet().count_v());
    }
    ASSERT_EQ(pa.control_count(), pb.control_count());
    for (std::size_t k = 0; k < pa.control_count(); ++k)
      for (int e = 0; e < 3; ++e) {  // bit for bit (NaN and -0 included)
        const double x = pa.controls()[k][e], y = pb.controls()[k][e];
        EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << pa.name << " control " << k;
      }
  }
  EXPECT_EQ(a.contacts.raw(), b.contacts.raw());
  EXPECT_EQ(a.groups.raw(), b.groups.raw());
}

TEST(BlendGraphCodec, RoundTripsEveryFieldExactly) {
  std::size_t graphs = 0;
  for (const auto& list : {collection_graphs(), inbetween_graphs(), std::vector<StructureGraph>{awkward_graph()}})
    for (const StructureGraph& g : list) {
      const std::string bytes = storage::encode_blend_graph(g);
      expect_same_graph(storage::decode_blend_graph(bytes, g.name), g);
      EXPECT_EQ(storage::encode_blend_graph(storage::decode_blend_graph(bytes, g.name)), bytes);
      ++graphs;
    }
  EXPECT_GT(graphs, 30u);
  // What a reader of the native text gets is what a reader of the bytes gets.
  for (const StructureGraph& g : inbetween_graphs())
    expect_same_graph(storage::decode_blend_graph(storage::encode_blend_graph(g), "x"),
                      storage::parse_native_graph(storage::format_native_graph(g), "x"));
}

TEST(BlendGraphCodec, WritesTheNativeTextByteForByte) {
  std::vector<StructureGraph> graphs = collection_graphs();
  for (StructureGraph& g : inbetween_graphs()) graphs.push_back(std::move(g));
  graphs.push_back(awkward_graph());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) graphs.push_back(random_number_graph(seed));
  StructureGraph empty;
  empty.name = "empty";
  graphs.push_back(empty);
  for (const StructureGraph& g : graphs) {
    const std::string want = storage::format_native_graph(g);
    EXPECT_EQ(storage::native_graph_json(g), want) << g.name;
    EXPECT_EQ(storage::blend_graph_json(storage::encode_blend_graph(g), g.name), want) << g.name;
  }
}

TEST(BlendGraphCodec, IsAboutAThirdOfTheText) {
  std::size_t bytes = 0, text = 0;
  for (const StructureGraph& g : inbetween_graphs()) {
    bytes += storage::encode_blend_graph(g).size();
    text += storage::format_native_graph(g).size();
  }
  EXPECT_LT(bytes * 2, text);
}

TEST(BlendGraphCodec, TruncatedOrDamagedBytesAreFormatErrorsNamingTheGraph) {
  const StructureGraph g = inbetween_graphs().at(5);
  const std::string bytes = storage::encode_blend_graph(g);
  const auto expect_error = [](const std::string& b, const std::string& what) {
    try {
      (void)storage::decode_blend_graph(b, "RUN/batch-7 graph");
      ADD_FAILURE() << what << ": no error";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("RUN/batch-7 graph"), std::string::npos) << e.what();
    }
    EXPECT_THROW(storage::check_blend_graph(b, "RUN/batch-7 graph"), FormatError) << what;
  };
  for (std::size_t n = 0; n < bytes.size(); ++n) expect_error(bytes.substr(0, n), "truncated at " + std::to_string(n));
  expect_error(bytes + '\0', "a trailing byte");
  std::string b = bytes;
  b[0] = 9;  // codec version
  expect_error(b, "codec 9");
  // Every byte flipped in turn: an error of its type, or (a number's byte) a graph that differs;
  // the check without building agrees with the decoder on every one.
  std::size_t errors = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    b = bytes;
    b[i] = static_cast<char>(~b[i]);
    bool checked = true;
    try {
      storage::check_blend_graph(b, "flipped");
    } catch (const FormatError&) {
      checked = false;
    }
    try {
      const StructureGraph d = storage::decode_blend_graph(b, "flipped");
      EXPECT_NE(storage::encode_blend_graph(d), bytes);
      EXPECT_TRUE(checked) << "byte " << i;
    } catch (const FormatError&) {
      EXPECT_FALSE(checked) << "byte " << i;
      ++errors;
    }
  }
  EXPECT_GT(errors, 0u);
  // A contact naming a part the graph does not have.
  StructureGraph bad = g;
  ASSERT_FALSE(bad.contacts.empty());
  bad.contacts[ContactId(0)].b = PartId(bad.parts.size() + 3);
  try {
    (void)storage::decode_blend_graph(storage::encode_blend_graph(bad), "bad");
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("contacts[0].parts[1]: part id"), std::string::npos) << e.what();
  }
}

/// A run of the chair → table pair with `paths` paths, to commit hand-made record bytes into.
storage::BlendManifest chair_table_manifest(std::uint32_t paths) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  storage::BlendManifest m;
  m.seed = 3;
  m.paths = paths;
  m.inbetweens = 6;
  m.distinct = 1;
  storage::BlendPairManifest p;
  p.source = m.add_shape(chair.name, "", storage::format_native_graph(chair));
  p.target = m.add_shape(table.name, "", storage::format_native_graph(table));
  const auto plan = prepare_blend(chair, table, testing::chair_to_table_correspondence(chair, table));
  for (const AugmentedNode& n : plan->graph().nodes) p.nodes.push_back(n.name);
  m.pairs.push_back(p);
  return m;
}

storage::BlendRecord chair_table_record(std::uint32_t path) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const auto plan = prepare_blend(chair, table, testing::chair_to_table_correspondence(chair, table));
  BlendOptions options{.paths = 2, .inbetweens = 6, .distinct = 1};
  options.describe = true;
  return storage::make_blend_record(0, blend_path(*plan, path, path_seed(3, path), options));
}

/// The record in format 1, as topomorph wrote it before the graph codec (graphs as native text).
std::string encode_format1(const storage::BlendRecord& r) {
  ByteWriter w;
  w.put(storage::kBlendRecordFormatText);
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
  for (const storage::BlendInBetweenRecord& b : r.inbetweens) {
    w.put(b.index);
    w.put(b.t);
    const PlausibilityScores& s = b.scores;
    w.put(s.global_symmetry);
    w.put(s.group_symmetry);
    w.put(s.contact);
    w.put(s.groups_checked);
    w.put(s.contacts_checked);
    w.put<std::uint8_t>((s.global_checked ? 1 : 0) | (s.global_rejected ? 2 : 0) | (s.group_rejected ? 4 : 0) |
                        (s.contact_rejected ? 8 : 0));
    w.put_bytes(storage::blend_graph_json(b.graph, "graph"));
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

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The message of the error consolidating the run in `dir` throws (empty: none).
std::string consolidation_error(const storage::BlendStore& store) {
  try {
    store.consolidate([](std::uint32_t, const std::vector<storage::BlendRecord>& r) {
      storage::BlendSelection s;
      for (const auto& rec : r) s.ranking.push_back(rec.path);
      return s;
    });
  } catch (const FormatError& e) {
    return e.what();
  }
  return {};
}

TEST(BlendRecordFormat, RoundTripsReadsFormatOneAndRefusesUnknownOrDamagedRecordsNamingTheBatch) {
  const storage::BlendRecord r = chair_table_record(1);
  ASSERT_FALSE(r.inbetweens.empty());
  const std::string bytes = storage::encode_blend_record(r);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[0]), storage::kBlendRecordFormat);
  EXPECT_EQ(storage::decode_blend_record(bytes), r);
  for (std::size_t n = 0; n < bytes.size(); n += 7)
    EXPECT_THROW((void)storage::decode_blend_record(bytes.substr(0, n)), FormatError);

  const testing::TempDir tmp;
  const auto run_with = [&](const std::string& name, std::string second) {
    storage::BlendStore store = storage::BlendStore::open(tmp / name, chair_table_manifest(2), false);
    store.commit({{0, storage::encode_blend_record(chair_table_record(0)), 0.0}});
    store.commit({{1, std::move(second), 0.0}});
    return consolidation_error(store);
  };
  // An intact run consolidates.
  EXPECT_EQ(run_with("intact", bytes), "");
  // A record of format 1 (graphs as JSON text, as an older topomorph wrote it) is read by the old
  // path: the same record, and the run consolidates to the same bytes.
  const std::string old = encode_format1(r);
  EXPECT_EQ(static_cast<std::uint8_t>(old[0]), storage::kBlendRecordFormatText);
  EXPECT_EQ(storage::decode_blend_record(old), r);
  EXPECT_EQ(run_with("old", old), "");
  EXPECT_EQ(file_bytes(tmp / "old" / "blends.h5"), file_bytes(tmp / "intact" / "blends.h5"));
  // A format this topomorph does not know: refused, naming the batch file.
  std::string unknown = bytes;
  unknown[0] = 7;
  std::string e = run_with("unknown", unknown);
  EXPECT_NE(e.find((tmp / "unknown" / "batches").string()), std::string::npos) << e;
  EXPECT_NE(e.find("format 7"), std::string::npos) << e;
  // A truncated record, and one whose in-between graph bytes are damaged (the part count of its
  // first graph, which follows the graph's name): typed errors naming the batch file and task.
  e = run_with("truncated", bytes.substr(0, bytes.size() - 9));
  EXPECT_NE(e.find((tmp / "truncated" / "batches").string()), std::string::npos) << e;
  EXPECT_NE(e.find("(task 1)"), std::string::npos) << e;
  const std::string& graph = r.inbetweens[0].graph;
  const std::size_t at = bytes.find(graph);
  ASSERT_NE(at, std::string::npos);
  std::string damaged = bytes;
  damaged[at + 1 + 8 + storage::decode_blend_graph(graph, "g").name.size()] = '\x7f';
  e = run_with("damaged", damaged);
  EXPECT_NE(e.find((tmp / "damaged" / "batches").string()), std::string::npos) << e;
  EXPECT_NE(e.find("in-between"), std::string::npos) << e;
}

}  // namespace
}  // namespace topomorph
