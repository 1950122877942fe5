// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/blend/inbetween_mesh.h: the meshes of whole in-betweens of a blend plan.
// Box tolerance: each part's mesh box lies within 0.05ℓ (ℓ the plan's mean input diagonal) of its
// skeleton's control box on every side — the generated parts are at most 0.04ℓ thick.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween_mesh.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "storage/correspondence_txt.h"
#include "storage/shape_io.h"
#include "tests/core/blend/reconstruction_fixtures.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

struct Pair {
  GeneratedShape a, b;
  std::shared_ptr<const BlendPlan> plan;
};

Pair chair_pair(std::uint64_t seed) {
  Pair p;
  p.a = generate_shape(Category::Chair, {}, shape_seed(seed, Category::Chair, 0));
  p.b = generate_shape(Category::Chair, {}, shape_seed(seed, Category::Chair, 1));
  p.plan = prepare_blend(p.a.graph, p.b.graph, correspond(p.a.graph, p.b.graph).correspondence);
  return p;
}

void expect_parts_in_their_boxes(const BlendPlan& plan, const InBetween& ib, const std::vector<InBetweenPartResult>& meshes) {
  ASSERT_EQ(meshes.size(), ib.graph.part_count());
  const double slack = 0.05 * plan.scale();
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Part& part = ib.graph.parts[PartId(i)];
    const TriangleMesh& m = meshes[i].mesh;
    ASSERT_FALSE(m.faces.empty()) << part.name;
    for (const Vec3& v : m.vertices) ASSERT_TRUE(v.allFinite()) << part.name;
    EXPECT_EQ(testing::closed_oriented_problem(m), "") << part.name << " (" << to_string(meshes[i].how) << ")";
    const Box3 got = m.bounding_box(), want = bounding_box(part.controls());
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(got.min()[a], want.min()[a], slack) << part.name << " axis " << a << " (" << to_string(meshes[i].how) << ")";
      EXPECT_NEAR(got.max()[a], want.max()[a], slack) << part.name << " axis " << a << " (" << to_string(meshes[i].how) << ")";
    }
  }
}

TEST(InBetweenMesh, MidBlendPartsAreReconstructedClosedAndInTheirBoxes) {
  const Pair p = chair_pair(5);
  const InBetween ib = evaluate_inbetween(*p.plan, default_blend_order(*p.plan), 0.45);
  const std::vector<BlendNodeId> nodes = nodes_to_reconstruct(*p.plan, ib);
  ASSERT_FALSE(nodes.empty());
  const BlendSurfaces surfaces = prepare_blend_surfaces(*p.plan, nodes);
  EXPECT_EQ(surfaces.prepared_count(), nodes.size());
  const std::vector<InBetweenPartResult> meshes = mesh_inbetween(*p.plan, surfaces, ib);
  std::size_t reconstructed = 0;
  for (const auto& r : meshes) reconstructed += r.how == InBetweenPartMesh::Reconstructed ? 1 : 0;
  EXPECT_EQ(reconstructed, nodes.size());
  expect_parts_in_their_boxes(*p.plan, ib, meshes);
}

TEST(InBetweenMesh, EndsAreTheInputMeshesMoved) {
  const Pair p = chair_pair(6);
  EXPECT_EQ(prepare_blend_surfaces(*p.plan, std::vector<BlendNodeId>{}).prepared_count(), 0u);  // none asked for
  EXPECT_FALSE(blended_nodes(*p.plan).empty());
  for (const double t : {0.0, 1.0}) {
    const InBetween ib = evaluate_inbetween(*p.plan, default_blend_order(*p.plan), t);
    EXPECT_TRUE(nodes_to_reconstruct(*p.plan, ib).empty());
    const std::vector<InBetweenPartResult> meshes = mesh_inbetween(*p.plan, BlendSurfaces{}, ib);
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      const AugmentedNode& node = p.plan->graph().nodes[ib.nodes[i]];
      const bool source = t == 0.0;
      EXPECT_EQ(meshes[i].how, source ? InBetweenPartMesh::MovedSource : InBetweenPartMesh::MovedTarget) << node.name;
      const TriangleMesh& input =
          source ? *p.plan->source().parts[node.source_part].mesh : *p.plan->target().parts[node.target_part].mesh;
      ASSERT_EQ(meshes[i].mesh.vertices.size(), input.vertices.size());
      double gap = 0.0;
      for (std::size_t v = 0; v < input.vertices.size(); ++v)
        gap = std::max(gap, (meshes[i].mesh.vertices[v] - input.vertices[v]).norm());
      EXPECT_LT(gap, 1e-9 * p.plan->scale()) << node.name;
    }
  }
}

TEST(InBetweenMesh, SurfacesPreparedOnceServeEveryInBetweenAndRepeatExactly) {
  const Pair p = chair_pair(8);
  const BlendSurfaces surfaces = prepare_blend_surfaces(*p.plan, blended_nodes(*p.plan));
  EXPECT_EQ(surfaces.prepared_count(), blended_nodes(*p.plan).size());
  const BlendOrder order = default_blend_order(*p.plan);
  for (const double t : {0.3, 0.7}) {
    const InBetween ib = evaluate_inbetween(*p.plan, order, t);
    const auto first = mesh_inbetween(*p.plan, surfaces, ib);
    expect_parts_in_their_boxes(*p.plan, ib, first);
    const auto again = mesh_inbetween(*p.plan, surfaces, ib);
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(first[i].mesh.vertices, again[i].mesh.vertices);
      EXPECT_EQ(first[i].mesh.faces, again[i].mesh.faces);
    }
  }
}

TEST(InBetweenMesh, BadInputNamesThePart) {
  Pair p = chair_pair(5);
  const InBetween ib = evaluate_inbetween(*p.plan, default_blend_order(*p.plan), 0.45);
  const std::vector<BlendNodeId> nodes = nodes_to_reconstruct(*p.plan, ib);
  ASSERT_FALSE(nodes.empty());
  std::size_t blended = 0;
  while (ib.nodes[blended] != nodes.front()) ++blended;
  const std::string name = ib.graph.parts[PartId(blended)].name;
  try {
    (void)mesh_inbetween_part(*p.plan, BlendSurfaces{}, ib, blended);
    ADD_FAILURE() << "no error for an unprepared part";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'" + name + "'"), std::string::npos) << e.what();
  }
  InBetween broken = ib;
  broken.graph.parts[PartId(blended)].controls()[0].x() = std::numeric_limits<double>::quiet_NaN();
  const BlendSurfaces surfaces = prepare_blend_surfaces(*p.plan, nodes);
  EXPECT_THROW((void)mesh_inbetween_part(*p.plan, surfaces, broken, blended), InvalidInput);
  // A source part without a mesh is named when its surfaces are prepared.
  const AugmentedNode& node = p.plan->graph().nodes[nodes.front()];
  StructureGraph bare = p.a.graph;
  bare.parts[node.source_part].mesh.reset();
  const auto plan = prepare_blend(bare, p.b.graph, correspond(p.a.graph, p.b.graph).correspondence);
  try {
    (void)prepare_blend_surfaces(*plan, nodes);
    ADD_FAILURE() << "no error for a part without a mesh";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'" + bare.parts[node.source_part].name + "'"), std::string::npos) << e.what();
  }
}

// The authors' skeletons do not span their meshes (the back panel's sheet runs through the
// panel's middle; matched to three bars it becomes one iso-line), so their part boxes are predicted
// from the inputs: a reconstructed part's box is its skeleton's control box widened on each side
// by the margins its two input meshes have around their aligned skeletons, interpolated at its
// local t; a moved part's box is its input mesh's box under its placement.
TEST(InBetweenMesh, AuthorsChairPairInBetween) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph s = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const StructureGraph t = storage::read_shape(dir / "Target" / "shortChair01.xml");
  const Correspondence c = resolve_names(storage::read_correspondence_txt(dir / "correspondence.txt"), s, t);
  const BlendPlan plan(s, t, c);
  const InBetween ib = evaluate_inbetween(plan, default_blend_order(plan), 0.5);
  const std::vector<BlendNodeId> nodes = nodes_to_reconstruct(plan, ib);
  ASSERT_FALSE(nodes.empty());
  const BlendSurfaces surfaces = prepare_blend_surfaces(plan, nodes);
  const auto meshes = mesh_inbetween(plan, surfaces, ib);
  ASSERT_EQ(meshes.size(), ib.graph.part_count());
  const double slack = 0.05 * plan.scale();
  const auto control_box = [](const PartGeometry& g) {
    return bounding_box(std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, g));
  };
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Part& part = ib.graph.parts[PartId(i)];
    const AugmentedNode& node = plan.graph().nodes[ib.nodes[i]];
    const TriangleMesh& m = meshes[i].mesh;
    ASSERT_FALSE(m.faces.empty()) << part.name;
    for (const Vec3& v : m.vertices) ASSERT_TRUE(v.allFinite()) << part.name;
    Box3 want;
    const bool margins =
        meshes[i].how == InBetweenPartMesh::Reconstructed ||
        (meshes[i].how == InBetweenPartMesh::Deformed && node.pair && node.source_part.is_valid() && node.target_part.is_valid());
    if (margins) {
      if (meshes[i].how == InBetweenPartMesh::Reconstructed) {
        EXPECT_EQ(testing::closed_oriented_problem(m), "") << part.name;
      }
      const double lt = meshes[i].how == InBetweenPartMesh::Deformed ? (ib.phases[i] == PartPhase::Source ? 0.0 : 1.0)
                                                                     : ib.local_t[ib.nodes[i]];
      const Box3 ms = plan.source().parts[node.source_part].mesh->bounding_box(), ks = control_box(node.pair->source);
      const Box3 mt = plan.target().parts[node.target_part].mesh->bounding_box(), kt = control_box(node.pair->target);
      const Box3 k = bounding_box(part.controls());
      want = Box3(Vec3(k.min() + (1 - lt) * (ms.min() - ks.min()) + lt * (mt.min() - kt.min())),
                  Vec3(k.max() + (1 - lt) * (ms.max() - ks.max()) + lt * (mt.max() - kt.max())));
    } else if (meshes[i].how == InBetweenPartMesh::Deformed) {
      continue;  // a grown / shrunk part carried onto a skeleton its fold does not explain
    } else {
      const bool from_source =
          meshes[i].how == InBetweenPartMesh::MovedSource || meshes[i].how == InBetweenPartMesh::ScaledSource;
      TriangleMesh input =
          from_source ? *plan.source().parts[node.source_part].mesh : *plan.target().parts[node.target_part].mesh;
      input.transform(ib.placement[i]);
      want = input.bounding_box();
    }
    const Box3 got = m.bounding_box();
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(got.min()[a], want.min()[a], slack) << part.name << " (" << to_string(meshes[i].how) << ") axis " << a;
      EXPECT_NEAR(got.max()[a], want.max()[a], slack) << part.name << " (" << to_string(meshes[i].how) << ") axis " << a;
    }
  }
}

}  // namespace
}  // namespace topomorph
