// SPDX-License-Identifier: GPL-3.0-or-later
// Whole shapes: bad input, determinism, the authors' chair pair, generated shapes of a seed the
// heuristics were not tuned on.
#include "core/ingest/ingest_shape.h"

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/evaluation/ground_truth.h"
#include "core/evaluation/precision_recall.h"
#include "core/geotopo/correspond.h"
#include "core/graph/validate.h"
#include "core/ingest/ingest_agreement.h"
#include "core/synthetic/collection.h"
#include "storage/correspondence_txt.h"
#include "storage/mesh_io.h"
#include "storage/shape_io.h"
#include "tests/core/ingest/ingest_builders.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

std::string message_of(const std::vector<PartMesh>& parts, const IngestOptions& o = {}) {
  try {
    (void)ingest_shape("bad", parts, o);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(IngestShape, BadMeshesAreTypedErrorsNamingThePartAndFile) {
  std::vector<PartMesh> parts = small_table();
  parts[2].mesh = TriangleMesh{};
  EXPECT_NE(message_of(parts).find("part 'leg_fr' (leg_fr.obj) has no vertices"), std::string::npos) << message_of(parts);
  parts = small_table();
  parts[1].mesh.vertices[0].z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of(parts).find("'leg_fl'"), std::string::npos);
  EXPECT_NE(message_of(parts).find("non-finite"), std::string::npos);
  parts = small_table();
  parts[3].mesh.faces.clear();
  EXPECT_NE(message_of(parts).find("'leg_bl' (leg_bl.obj) has no faces"), std::string::npos);
  parts = small_table();
  parts[4].name = "leg_fl";
  EXPECT_NE(message_of(parts).find("repeats a part name"), std::string::npos);
  EXPECT_THROW((void)ingest_shape("none", {}), InvalidInput);
}

TEST(IngestShape, PartsThatTouchNothingFailUnlessAllowedThenTheyAreNamed) {
  std::vector<PartMesh> parts = small_table();
  parts.push_back(named("lamp", box_mesh({2, 2, 0}, {2.1, 2.1, 0.5})));
  const std::string m = message_of(parts);
  EXPECT_NE(m.find("not connected"), std::string::npos) << m;
  EXPECT_NE(m.find("'lamp' (lamp.obj) touches no other part"), std::string::npos) << m;
  IngestOptions o;
  o.allow_disconnected = true;
  const IngestResult r = ingest_shape("loose", parts, o);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].text(), "part 5 'lamp': touches no other part");
  EXPECT_TRUE(validate(r.graph).empty());
}

TEST(IngestShape, IsDeterministicAndKeepsMeshesAndSamples) {
  // Without the skeleton every step is a pure function of the meshes: identical graphs.
  IngestOptions axis_only;
  axis_only.use_skeleton = false;
  EXPECT_EQ(ingest_shape("table", small_table(), axis_only).graph, ingest_shape("table", small_table(), axis_only).graph);
  // CGAL's skeleton orders some internal sets by heap address, so its points vary by ~0.1 mm from
  // call to call; the decisions do not, and the curves agree to well under a millimetre.
  const IngestResult a = ingest_shape("table", small_table());
  const IngestResult b = ingest_shape("table", small_table());
  EXPECT_EQ(a.graph.contacts.size(), b.graph.contacts.size());
  EXPECT_EQ(a.graph.groups.size(), b.graph.groups.size());
  for (PartId p : a.graph.parts.ids()) {
    ASSERT_EQ(a.graph.parts[p].kind(), b.graph.parts[p].kind());
    for (std::size_t k = 0; k < a.graph.parts[p].control_count(); ++k)
      EXPECT_LT((a.graph.parts[p].controls()[k] - b.graph.parts[p].controls()[k]).norm(), 1e-3);
  }
  EXPECT_TRUE(validate(a.graph).empty());
  for (const Part& p : a.graph.parts) {
    ASSERT_TRUE(p.mesh.has_value());
    EXPECT_FALSE(p.surface_samples.empty());
    EXPECT_TRUE(p.mesh_path.empty());  // the caller decides where meshes go
  }
  EXPECT_EQ(a.graph.parts[PartId(0)].kind(), PartKind::Sheet);
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(a.graph.parts[PartId(k)].control_count(), 30u);
  // Legs are oriented bottom → top.
  EXPECT_LT(a.graph.parts[PartId(1)].point(0, 0).z(), a.graph.parts[PartId(1)].point(1, 0).z());
}

TEST(IngestShape, UpAxisAndScaleBringInputIntoTheZUpMetreFrame) {
  const Affine3 m = input_transform(UpAxis::Y, 0.01);
  const Vec3 p = m * Vec3(100, 200, 300);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), -3.0, 1e-12);
  EXPECT_NEAR(p.z(), 2.0, 1e-12);
  EXPECT_EQ(input_transform(UpAxis::Z, 1.0).matrix(), Affine3::Identity().matrix());
  EXPECT_THROW((void)input_transform(UpAxis::Z, 0.0), InvalidInput);
}

TEST(RealChairPair, IngestedMeshesAgreeWithTheAuthorsGraphsAndGeoTopoStaysPerfect) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph source = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const StructureGraph target = storage::read_shape(dir / "Target" / "shortChair01.xml");
  const IngestResult s = ingest_shape(source.name, storage::read_part_meshes(dir / "Source" / "meshes"));
  const IngestResult t = ingest_shape(target.name, storage::read_part_meshes(dir / "Target" / "meshes"));
  const IngestAgreement as = compare_to_reference(s.graph, source), at = compare_to_reference(t.graph, target);
  // Every part is the kind the authors chose (Back and Seat sheets, the rest curves).
  EXPECT_EQ(as.parts, 12u);
  EXPECT_EQ(as.kind_rate(), 1.0);
  EXPECT_EQ(at.kind_rate(), 1.0);
  // The target's contacts are exactly the authors'; the source finds most of theirs and also the
  // touches they left out (seat bars under the seat).
  EXPECT_EQ(at.contacts_correct, at.contacts_truth);
  EXPECT_EQ(at.contacts_predicted, at.contacts_truth);
  EXPECT_GE(as.contact_recall(), 0.85);
  // The translation row of back bars and the side posts' reflection pair are the authors' groups.
  EXPECT_GE(at.groups_found, 2u);
  // Our curves lie within 1% of the diagonal of theirs on average.
  EXPECT_LT(as.mean_curve_distance(), 0.01);
  EXPECT_LT(at.mean_curve_distance(), 0.01);
  EXPECT_LT(as.mean_sheet_distance(), 0.03);

  const auto truth_names = storage::read_correspondence_txt(dir / "correspondence.txt");
  const GeoTopoResult r = correspond(s.graph, t.graph);
  const PairScore score = score_pairs(r.correspondence.pairs(), ground_truth_pairs(resolve_names(truth_names, s.graph, t.graph)));
  EXPECT_EQ(score.precision, 1.0);
  EXPECT_EQ(score.recall, 1.0);
}

TEST(GeneratedShapes, AgreementHoldsOnASeedTheHeuristicsWereNotTunedOn) {
  // Tuned on seed 2026 (the default collection); checked here on seed 7, two shapes per category.
  CollectionSpec spec;
  spec.count = 2;
  spec.seed = 7;
  IngestAgreement all;
  for (const CollectionShape& shape : generate_collection(spec)) {
    if (shape.category == Category::Velocipede) continue;  // 40+ parts: covered by bench ingest
    std::vector<PartMesh> parts;
    for (const Part& p : shape.shape.graph.parts) parts.push_back({p.name, p.name, *p.mesh});
    IngestOptions o;
    o.allow_disconnected = true;
    const IngestResult r = ingest_shape(shape.name, parts, o);
    EXPECT_TRUE(validate(r.graph).empty()) << shape.name;
    all.add(compare_to_reference(r.graph, shape.shape.graph));
  }
  EXPECT_GE(all.kind_rate(), 0.9);
  EXPECT_GE(all.contact_recall(), 0.95);
  EXPECT_GE(all.contact_precision(), 0.6);
  EXPECT_GE(all.group_recall(), 0.7);
  EXPECT_LT(all.mean_curve_distance(), 0.01);
  EXPECT_LT(all.mean_sheet_distance(), 0.01);
}

}  // namespace
}  // namespace topomorph
