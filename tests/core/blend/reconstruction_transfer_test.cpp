// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/blend/structure_transfer.h: the source's meshes carried onto the target's structure.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/blend/structure_transfer.h"
#include "core/common/errors.h"
#include "core/synthetic/collection.h"
#include "storage/shape_io.h"
#include "tests/core/blend/reconstruction_fixtures.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

// Volume of the intersection of two boxes over the smaller box's volume (0 when apart). Thin
// parts' boxes are padded by `pad` metres on every side so a flat plate still has a volume.
double overlap_ratio(Box3 a, Box3 b, double pad) {
  a.extend(Vec3(a.min() - Vec3::Constant(pad)));
  a.extend(Vec3(a.max() + Vec3::Constant(pad)));
  b.extend(Vec3(b.min() - Vec3::Constant(pad)));
  b.extend(Vec3(b.max() + Vec3::Constant(pad)));
  const Box3 i = a.intersection(b);
  if (i.isEmpty()) return 0.0;
  return i.volume() / std::min(a.volume(), b.volume());
}

void expect_meshes_follow_their_targets(const StructureGraph& source, const StructureGraph& target,
                                        const StructureTransferResult& r) {
  ASSERT_EQ(r.parts.size(), r.graph.part_count());
  const double pad = 0.01 * target.bounding_box().diagonal().norm();
  std::size_t apart = 0;
  for (const TransferredPart& tp : r.parts) {
    const Part& part = r.graph.parts[tp.part];
    ASSERT_TRUE(part.mesh.has_value()) << part.name;
    ASSERT_FALSE(part.mesh->faces.empty()) << part.name;
    EXPECT_EQ(part.mesh->faces, source.parts[tp.source].mesh->faces) << part.name;  // connectivity kept
    for (const Vec3& v : part.mesh->vertices) ASSERT_TRUE(v.allFinite()) << part.name;
    const double o = overlap_ratio(part.mesh->bounding_box(), target.parts[tp.target].mesh->bounding_box(), pad);
    if (o < 0.3) {
      ++apart;
      ADD_FAILURE() << part.name << " carried onto " << target.parts[tp.target].name << " overlaps its box by " << o;
    }
  }
  EXPECT_EQ(apart, 0u);
}

TEST(TransferStructure, OntoItselfLeavesMeshesInPlace) {
  const GeneratedShape shape = generate_shape(Category::Chair, {}, shape_seed(11, Category::Chair, 0));
  const StructureGraph& g = shape.graph;
  const StructureTransferResult r = transfer_structure(g, g);
  EXPECT_TRUE(r.dropped.empty());
  ASSERT_EQ(r.graph.part_count(), g.part_count());
  const double tolerance = 1e-6 * g.bounding_box().diagonal().norm();
  for (const TransferredPart& tp : r.parts) {
    const Part& part = r.graph.parts[tp.part];
    EXPECT_EQ(tp.source, tp.target) << part.name;
    const TriangleMesh& before = *g.parts[tp.source].mesh;
    ASSERT_EQ(part.mesh->vertices.size(), before.vertices.size()) << part.name;
    double gap = 0.0;
    for (std::size_t i = 0; i < before.vertices.size(); ++i)
      gap = std::max(gap, (part.mesh->vertices[i] - before.vertices[i]).norm());
    EXPECT_LT(gap, tolerance) << part.name;
  }
}

TEST(TransferStructure, OntoAnotherShapeMovesEveryMeshOntoItsTargetPart) {
  for (const Category category : {Category::Chair, Category::Table, Category::Bed}) {
    const GeneratedShape a = generate_shape(category, {}, shape_seed(11, category, 0));
    const GeneratedShape b = generate_shape(category, {}, shape_seed(11, category, 1));
    const StructureTransferResult r = transfer_structure(a.graph, b.graph);
    SCOPED_TRACE(std::string(to_string(category)) + (r.correspondence.reversed ? " (backward search)" : " (forward search)"));
    expect_meshes_follow_their_targets(a.graph, b.graph, r);
    // Every source part is carried somewhere unless the backward search left it unmatched.
    for (const Part& p : a.graph.parts) {
      const bool present = r.graph.find_part(p.name).has_value();
      const bool dropped =
          std::any_of(r.dropped.begin(), r.dropped.end(), [&](PartId d) { return a.graph.parts[d].name == p.name; });
      EXPECT_NE(present, dropped) << p.name;
    }
  }
}

TEST(TransferStructure, AuthorsChairOntoTheShortChair) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph s = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const StructureGraph t = storage::read_shape(dir / "Target" / "shortChair01.xml");
  const StructureTransferResult r = transfer_structure(s, t);
  expect_meshes_follow_their_targets(s, t, r);
}

TEST(TransferStructure, SourcePartWithoutMeshIsNamed) {
  GeneratedShape a = generate_shape(Category::Table, {}, shape_seed(11, Category::Table, 0));
  const GeneratedShape b = generate_shape(Category::Table, {}, shape_seed(11, Category::Table, 1));
  Part& first = a.graph.parts[PartId{2}];
  first.mesh.reset();
  try {
    (void)transfer_structure(a.graph, b.graph);
    ADD_FAILURE() << "no error for a part without a mesh";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'" + first.name + "'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace topomorph
