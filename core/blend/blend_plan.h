// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: everything about one blended pair that is computed once and shared, read-only, by all
// its paths (STYLE §14: precompute-once objects are explicit and immutable).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/blend/augmented_graph.h"
#include "core/blend/blend_frame.h"
#include "core/blend/blend_op.h"
#include "core/blend/part_morph.h"
#include "core/blend/plausibility.h"
#include "core/blend/seed_region.h"
#include "core/blend/structure_path.h"
#include "core/geometry/bspline_basis.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// Options of the per-pair preparation.
struct BlendPlanOptions {
  /// Search the quarter turn about z that best aligns the matched parts (align_target_frame); off:
  /// the target is only translated onto the source's bottom centre.
  bool align_turns = true;
  /// Relinking (thesis §4.4.5 "Structure preservation"): two handles closer than this in parameter
  /// space fall back to translating by the mean (the code's deformTwoHandles: 0.25; here 0.2 as
  /// GeoTopo's propagation); a fitted scale outside [min, max] is clamped, the part centred between
  /// its two contacts; the scale never makes a part larger than 1.25 × its larger input size.
  double relink_min_parameter_gap = 0.2;
  /// Relinking sweeps: the first places each part from the parts placed before it (the thesis'
  /// order); each further one refits every part to all its neighbours.
  std::size_t relink_sweeps = 2;
  double relink_min_scale = 0.25;
  double relink_max_scale = 4.0;
  StructurePathOptions paths{};
  /// Hard thresholds of the implausibility filters (thesis §4.4.6).
  PlausibilityThresholds thresholds{};
};

/// One global mirror plane per input (its best vertical plane) and whether it counts as symmetric.
struct GlobalSymmetryReference {
  MirrorPlane source;
  MirrorPlane target;
  bool both_symmetric = false;  ///< both deviations below PlausibilityThresholds::symmetric_input × ℓ
};

/// A symmetry group of an input to re-check in in-betweens (thesis §4.4.6 "Part group symmetry").
struct GroupCheck {
  bool from_source = true;
  SymmetryKind kind = SymmetryKind::Reflection;
  std::vector<BlendNodeId> members;  ///< the nodes holding the members in that input's pure state
  /// The members' counterparts on the other input are symmetric too (one group there, or clones of
  /// one part), so the symmetry is also required mid-op when all members share one local time.
  bool persists = false;
  /// The deviation the group has in its own input, in units of ℓ (checks are kept only for groups
  /// symmetric there within PlausibilityThresholds::group_symmetry, so the inputs always pass).
  double input_deviation = 0.0;
};

/// The per-pair preparation of a blend (thesis §4.4.1-4.4.6): the target in the blend frame, the
/// augmented graphs, aligned part pairs and their morph encodings, null seeds, crossing paths, ops and
/// their ordering constraints, and the filters' references. Immutable after construction: any
/// number of threads may read it at once (every path of the pair shares one plan).
class BlendPlan {
 public:
  /// Prepares the pair. `target` is copied and mapped into the source's frame (BlendFrame).
  /// Cost: O(parts² + contacts · samples) plus one Dijkstra per two-handle seed and crossing; a few
  /// milliseconds for 20-part shapes.
  /// \pre both graphs pass validate().
  /// \throw InvalidInput when a graph fails validate() (naming the shape and the first problem) or a
  ///        match has an empty side; NotFound when the correspondence names a part a graph lacks.
  BlendPlan(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence,
            const BlendPlanOptions& options = {});

  [[nodiscard]] const StructureGraph& source() const { return source_; }
  /// The target as given (its own frame).
  [[nodiscard]] const StructureGraph& target_input() const { return target_input_; }
  /// The target in the blend frame (= frame().target_to_source applied to target_input()).
  [[nodiscard]] const StructureGraph& target() const { return target_; }
  [[nodiscard]] const BlendFrame& frame() const { return frame_; }
  [[nodiscard]] const Correspondence& correspondence() const { return correspondence_; }
  [[nodiscard]] const AugmentedGraph& graph() const { return graph_; }
  [[nodiscard]] const BlendPlanOptions& options() const { return options_; }

  [[nodiscard]] const IdVector<BlendOpId, BlendOp>& ops() const { return ops_; }
  [[nodiscard]] BlendOpId op_of(BlendNodeId n) const { return op_of_[n]; }
  /// Ops that must finish before others start (from seeds), deduplicated.
  [[nodiscard]] const std::vector<OpDependency>& dependencies() const { return dependencies_; }
  /// Position of each op in the default schedule (thesis / code: shrink, then morph, split and merge,
  /// then grow; sheets before curves, by descending valence).
  [[nodiscard]] std::size_t default_rank(BlendOpId op) const { return default_rank_[op]; }

  /// The seed of a Grow / Shrink node (nullptr for other nodes).
  [[nodiscard]] const NullSeed* seed_of(BlendNodeId n) const;
  [[nodiscard]] const std::vector<NullSeed>& seeds() const { return seeds_; }
  /// The morph encoding of a node with an aligned pair (Morph, SplitPiece, MergePiece).
  [[nodiscard]] const PartMorph* morph_of(BlendNodeId n) const { return morphs_[n] ? &*morphs_[n] : nullptr; }
  /// Crossing contacts whose structure path was found, and their paths (parallel vectors).
  [[nodiscard]] const std::vector<CrossingContact>& crossings() const { return crossings_; }
  [[nodiscard]] const std::vector<StructurePath>& crossing_paths() const { return crossing_paths_; }
  /// Index into crossings() of the crossing an edge belongs to, or −1.
  [[nodiscard]] int crossing_of(BlendEdgeId e) const { return crossing_of_edge_[e]; }
  /// Nodes from the best to the worst relink root (blended roles first, then parts in no symmetry
  /// group, more edges, sheets, size).
  [[nodiscard]] const std::vector<BlendNodeId>& root_preference() const { return root_preference_; }
  [[nodiscard]] std::size_t root_rank(BlendNodeId n) const { return root_rank_[n]; }
  /// Per node, the edges touching it.
  [[nodiscard]] const std::vector<BlendEdgeId>& edges_of(BlendNodeId n) const { return edges_of_[n]; }
  /// Whether each side's input part of a node is a curve (how its input coordinates read).
  [[nodiscard]] bool source_input_is_curve(BlendNodeId n) const { return source_curve_[n] != 0; }
  [[nodiscard]] bool target_input_is_curve(BlendNodeId n) const { return target_curve_[n] != 0; }
  /// Largest control count a node takes in any state (scratch sizing).
  [[nodiscard]] std::size_t max_controls(BlendNodeId n) const { return max_controls_[n]; }
  /// Largest control-box diagonal a node has in its input states (metres): relinking never scales
  /// a part beyond 1.25 times it.
  [[nodiscard]] double max_extent(BlendNodeId n) const { return max_extent_[n]; }

  /// ℓ: mean bounding-box diagonal of source and target (metres).
  [[nodiscard]] double scale() const { return scale_; }
  /// Lowest z of the source and the (aligned) target: the floor the in-betweens stand on.
  [[nodiscard]] double source_floor() const { return source_floor_; }
  [[nodiscard]] double target_floor() const { return target_floor_; }
  [[nodiscard]] const GlobalSymmetryReference& global_symmetry() const { return global_symmetry_; }
  [[nodiscard]] const std::vector<GroupCheck>& group_checks() const { return group_checks_; }

  /// Clamped basis values at `samples` uniform parameters for `controls` controls, cached at
  /// construction for every count the plan's geometry uses and the filters' sample counts; nullptr for
  /// other counts.
  [[nodiscard]] const std::vector<BasisAtParameter>* basis_table(std::size_t controls, std::size_t samples) const;

 private:
  void build_basis_tables();
  StructureGraph source_;
  StructureGraph target_input_;
  StructureGraph target_;
  BlendFrame frame_;
  Correspondence correspondence_;
  BlendPlanOptions options_;
  AugmentedGraph graph_;
  IdVector<BlendOpId, BlendOp> ops_;
  IdVector<BlendNodeId, BlendOpId> op_of_;
  std::vector<OpDependency> dependencies_;
  IdVector<BlendOpId, std::size_t> default_rank_;
  std::vector<NullSeed> seeds_;
  IdVector<BlendNodeId, int> seed_index_;
  IdVector<BlendNodeId, std::optional<PartMorph>> morphs_;
  std::vector<CrossingContact> crossings_;
  std::vector<StructurePath> crossing_paths_;
  IdVector<BlendEdgeId, int> crossing_of_edge_;
  std::vector<BlendNodeId> root_preference_;
  IdVector<BlendNodeId, std::size_t> root_rank_;
  IdVector<BlendNodeId, std::vector<BlendEdgeId>> edges_of_;
  IdVector<BlendNodeId, std::uint8_t> source_curve_, target_curve_;
  IdVector<BlendNodeId, std::size_t> max_controls_;
  IdVector<BlendNodeId, double> max_extent_;
  double scale_ = 1.0;
  double source_floor_ = 0.0, target_floor_ = 0.0;
  GlobalSymmetryReference global_symmetry_;
  std::vector<GroupCheck> group_checks_;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<BasisAtParameter>> basis_tables_;
};

/// The plan of a pair, shared (what sample_blend_paths and workers hold).
[[nodiscard]] std::shared_ptr<const BlendPlan> prepare_blend(const StructureGraph& source, const StructureGraph& target,
                                                             const Correspondence& correspondence,
                                                             const BlendPlanOptions& options = {});

/// Sample counts of the filters' point sets: sparse queries and dense references per part (curves:
/// e points, sheets: e × e).
inline constexpr std::size_t kFilterQueryCurve = 7, kFilterQuerySheet = 4;
inline constexpr std::size_t kFilterReferenceCurve = 25, kFilterReferenceSheet = 7;

}  // namespace topomorph
