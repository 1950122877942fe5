// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the machinery behind evaluate_inbetween / blend_path / blend_parts: one order of one
// plan, evaluated at successive times with reused scratch (internal).
#pragma once

#include <cstdint>
#include <vector>

#include "core/blend/blend_plan.h"
#include "core/blend/inbetween.h"

namespace topomorph::detail {

enum class NodeMode : std::uint8_t { Absent, Before, Blend, After };

/// Evaluates one order of one plan. Holds per-node scratch geometry sized once; successive
/// evaluate() calls reuse it and the relink order of the last phase pattern (the breadth-first
/// order only changes when some op starts or ends). Not thread-safe; one per thread.
class BlendEvaluator {
 public:
  /// \throw NotFound / InvalidInput for a malformed order (check_order).
  BlendEvaluator(const BlendPlan& plan, const BlendOrder& order, BlendAnchor anchor);

  /// The state at global time t: geometry of every present node, relinked and anchored.
  /// \throw InvalidInput for t outside [0, 1].
  void evaluate(double t);
  /// The state of an in-between's graph as given (for re-scoring an edited in-between).
  void load(const InBetween& inbetween);
  /// The filters on the current state.
  [[nodiscard]] PlausibilityScores score();
  /// The current state as an in-between (graph, nodes, phases, placement, local times, scores).
  [[nodiscard]] InBetween emit(const PlausibilityScores& scores) const;

 private:
  struct NodeGeometry {
    std::vector<Vec3> controls;
    std::size_t count_u = 0;
    std::size_t count_v = 1;  // 1 for a curve
    Affine3 placement = Affine3::Identity();
  };
  struct Constraint {
    Vec3 now;
    Vec3 wanted;
    PartCoord at;
    bool earlier = true;  // from a part placed before this one in the relink order
  };
  struct Step {
    BlendNodeId node;
    bool fixed = false;
    bool hanging = false;  // reached only through a growing / shrinking part: hangs from it
  };

  void set_times(double t);
  void intrinsic(BlendNodeId n);
  void rebuild_schedule();
  void relink();
  void constrain(BlendNodeId n);
  void fit_constraints(BlendNodeId n);
  void place_null(BlendNodeId n);
  void anchor_floor();
  void translate(BlendNodeId n, const Vec3& d);
  void apply(BlendNodeId n, const Affine3& map);

  [[nodiscard]] bool present(BlendNodeId n) const { return mode_[n.index()] != NodeMode::Absent; }
  [[nodiscard]] bool floating(BlendNodeId n) const;
  [[nodiscard]] bool active(BlendEdgeId e) const;
  /// An edge of a growing / shrinking node on its own side, to a present solid node: what a part
  /// reached only through that node hangs from.
  [[nodiscard]] bool hang_edge(BlendEdgeId e, BlendNodeId* floating_end) const;
  [[nodiscard]] PartCoord hang_coord(BlendEdgeId e, BlendNodeId n) const;
  [[nodiscard]] PartCoord from_common(BlendNodeId n, PartCoord c) const;
  [[nodiscard]] PartCoord coord(BlendEdgeId e, BlendNodeId n) const;
  [[nodiscard]] Vec3 delta(BlendEdgeId e) const;
  [[nodiscard]] Vec3 point(BlendNodeId n, PartCoord c) const;
  [[nodiscard]] Vec3 path_point(const StructurePath& path, double s, NodePoint* nearest) const;
  [[nodiscard]] bool crossing_owner_sliding(BlendNodeId n, int* crossing) const;
  /// Appends node n's dense references and sparse queries (the filters' samples) to the buffers.
  void sample(BlendNodeId n);

  const BlendPlan& plan_;
  BlendAnchor anchor_;
  IdVector<BlendOpId, double> start_;  // slot start per op (+inf when in no slot)
  IdVector<BlendOpId, std::uint8_t> scheduled_;
  double slots_ = 1.0;
  double t_ = 0.0;
  IdVector<BlendOpId, double> op_t_;
  std::vector<double> lt_;      // per node
  std::vector<NodeMode> mode_;  // per node
  std::vector<NodeGeometry> geometry_;
  std::vector<std::uint8_t> placed_;
  std::vector<std::uint8_t> hanging_;          // per node, from the schedule
  std::vector<std::size_t> rank_in_schedule_;  // per node, its position in schedule_
  // Per node: a finished Shrink node kept as a point at its seed (not emitted), which parts that hung
  // from it keep hanging from while they have not reached their target state.
  std::vector<std::uint8_t> ghost_;
  std::vector<std::uint8_t> phase_key_, schedule_key_;
  std::vector<Step> schedule_;
  std::vector<Constraint> constraints_;
  std::vector<BlendNodeId> frontier_, neighbours_;
  std::vector<Vec3> queries_, references_;
  std::vector<std::size_t> query_begin_, query_count_, reference_begin_, reference_count_;  // per node
  std::vector<BasisAtParameter> local_u_, local_v_;  // basis of counts the plan has no table for
  AxisSortedPoints sorted_references_;               // references_ for the global mirror check
};

}  // namespace topomorph::detail
