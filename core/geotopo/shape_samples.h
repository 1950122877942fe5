// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a shape prepared once for the GeoTopo energy and search (thesis §3.3-3.4): normalised
// geometry, sample basis weights, original structural rods, symmetry-group nodes and their solidity.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/ids.h"
#include "core/common/math.h"
#include "core/geotopo/geotopo_options.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// Index of a search node: a symmetry group of parts, or a single part (thesis §3.3).
using SearchGroupId = StrongId<struct SearchGroupTag>;

/// Basis weights of one point on a part: point = Σ_a Σ_b wu[a]·wv[b]·control(first_u + a, first_v + b).
/// Curves have count_v = 1, wv = {1}. Samples are linear in the controls, so deformation only needs
/// these weights, never a spline evaluation.
struct SampleBasis {
  std::uint32_t first_u = 0;
  std::uint32_t first_v = 0;
  std::uint32_t count_u = 0;
  std::uint32_t count_v = 1;
  std::array<double, 4> wu{};
  std::array<double, 4> wv{};
};

/// Weights of part `part` at (u, v); the control grid is taken from the part itself.
[[nodiscard]] SampleBasis sample_basis(const Part& part, double u, double v);
/// Point of a control grid (count_v controls per u-row; 1 for curves) under basis b.
[[nodiscard]] Vec3 apply_basis(const SampleBasis& b, std::span<const Vec3> controls, std::size_t count_v);

/// The original structural rods of one contact (thesis Fig. 3.4): n_a × n_b sample pairs.
struct ContactRods {
  PartId a;
  PartId b;
  std::uint32_t n_a = 0;
  std::uint32_t n_b = 0;
  std::uint32_t unit_offset = 0;  ///< first of n_a·n_b unit rod vectors (a_i − b_j)/|a_i − b_j| (0 if coincident)
  double shortest = 0.0;          ///< d: shortest original rod (unit-height units)
  double longest = 0.0;           ///< f: longest original rod
  bool is_line = false;           ///< a LINE contact (seam); proximity still uses the middle coordinate
  SampleBasis mid_a, mid_b;       ///< contact point on each side (the middle coordinate)
  SampleBasis first_a, last_a, first_b, last_b;
  PartCoord coord_a, coord_b, first_coord_a, last_coord_a, first_coord_b, last_coord_b;
  Vec3 offset = Vec3::Zero();  ///< original contact displacement point_a − point_b (kept by propagation)
};

/// One search node: the members of a symmetry group, or one part.
struct SearchGroup {
  std::vector<PartId> members;
  SymmetryKind kind = SymmetryKind::Unknown;  ///< Unknown for single parts and undetectable groups
  SymmetryGenerator generator;
  std::vector<double> member_angle;              ///< rotation groups: angle of each member about the axis from member 0
  Vec3 axis_point = Vec3::Zero();                ///< rotation groups: centroid of the member centres (original)
  Box3 box;                                      ///< box of the members' controls (prepared frame)
  Vec3 normalized_centre = Vec3::Constant(0.5);  ///< box centre in the shape box, (c − min)/size per axis
  std::vector<Vec3> member_position;             ///< member centres normalised in the group box (0.5 on flat axes)
  std::vector<SearchGroupId> neighbours;         ///< groups with a member in contact with a member of this one
  double solidity = 1.0;                         ///< s of the split term (thesis §3.4.3)
  double volume = 0.0;   ///< Σ member volumes (m³ in the prepared frame; mesh hulls or abstraction proxies)
  bool is_loop = false;  ///< first member is a closed curve (|end − start| < 0.01 · length)
  [[nodiscard]] bool is_single() const { return members.size() == 1; }
};

/// Options that change what a ShapeSamples holds (a subset of GeoTopoOptions).
struct ShapeSamplesOptions {
  std::size_t samples_per_direction = 6;
  bool use_symmetry = true;
  SolidityForm solidity = SolidityForm::PcaFill;
  std::size_t max_cut_pieces = 6;
  /// Extra rigid map applied after normalisation (the 180° / 90° alignment turns about +z).
  Affine3 placement = Affine3::Identity();
  bool normalize = true;  ///< scale to unit height, bottom centre at the origin (thesis §3.5)
};

[[nodiscard]] ShapeSamplesOptions shape_samples_options(const GeoTopoOptions& options);

/// A shape prepared once and then read by any number of searches, from any number of threads
/// (immutable after construction; thesis §3.4.3 sampling, §3.3 group nodes).
///
/// The prepared graph is the input under `to_prepared()`: unit height (z up), bottom centre at the
/// origin, then `placement`. Lengths below are in these unit-height units. Part meshes and surface
/// samples are read during preparation (volumes, solidity) and not kept.
class ShapeSamples {
 public:
  /// \pre graph passes validate() and has at least one part.
  /// \throw InvalidInput naming the shape and the first problem found (empty graph, NaN, bad ids, …)
  explicit ShapeSamples(const StructureGraph& graph, const ShapeSamplesOptions& options = {});

  [[nodiscard]] const StructureGraph& graph() const { return graph_; }
  [[nodiscard]] const Affine3& to_prepared() const { return to_prepared_; }
  [[nodiscard]] const ShapeSamplesOptions& options() const { return options_; }
  [[nodiscard]] std::size_t part_count() const { return graph_.parts.size(); }
  [[nodiscard]] std::size_t samples_per_direction() const { return options_.samples_per_direction; }

  /// Samples of a part: e (curve) or e² (sheet, u-major).
  [[nodiscard]] std::uint32_t sample_count(PartId p) const { return sample_count_[p]; }
  [[nodiscard]] std::uint32_t sample_offset(PartId p) const { return sample_offset_[p]; }
  [[nodiscard]] std::uint32_t control_offset(PartId p) const { return control_offset_[p]; }
  [[nodiscard]] std::uint32_t control_count(PartId p) const { return control_count_[p]; }
  [[nodiscard]] std::uint32_t count_v(PartId p) const { return count_v_[p]; }
  [[nodiscard]] std::size_t total_samples() const { return original_samples_.size(); }
  [[nodiscard]] std::size_t total_controls() const { return total_controls_; }
  [[nodiscard]] std::span<const SampleBasis> sample_basis(PartId p) const {
    return {basis_.data() + sample_offset_[p], sample_count_[p]};
  }
  [[nodiscard]] std::span<const Vec3> original_samples(PartId p) const {
    return {original_samples_.data() + sample_offset_[p], sample_count_[p]};
  }
  /// Original samples of piece `piece` of `pieces` equal parameter ranges of a curve (2 ≤ pieces ≤
  /// max_cut_pieces); the whole part for pieces == 1.
  [[nodiscard]] std::span<const Vec3> piece_samples(PartId p, std::size_t piece, std::size_t pieces) const;

  [[nodiscard]] const IdVector<ContactId, ContactRods>& contacts() const { return contacts_; }
  [[nodiscard]] std::span<const ContactId> contacts_of(PartId p) const { return contacts_of_[p]; }
  [[nodiscard]] const Vec3& rod_unit(std::size_t index) const { return units_[index]; }
  [[nodiscard]] std::span<const PartId> neighbours(PartId p) const { return neighbours_[p]; }

  [[nodiscard]] const IdVector<SearchGroupId, SearchGroup>& groups() const { return groups_; }
  [[nodiscard]] SearchGroupId group_of(PartId p) const { return group_of_[p]; }
  /// The code's fixed visiting order of the groups (ALGORITHM-NOTES "Search").
  [[nodiscard]] const std::vector<SearchGroupId>& search_order() const { return order_; }
  /// Volume of a part (mesh hull, or the abstraction proxy when the part has no mesh).
  [[nodiscard]] double part_volume(PartId p) const { return part_volume_[p]; }
  /// Global mirror plane normal: 0 = x, 1 = y, −1 = none clear (ScorerLib's two candidates).
  [[nodiscard]] int mirror_axis() const { return mirror_axis_; }
  /// Bytes held (vector payloads and the prepared graph), for memory bounds of shape caches.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  StructureGraph graph_;
  Affine3 to_prepared_ = Affine3::Identity();
  ShapeSamplesOptions options_;
  IdVector<PartId, std::uint32_t> sample_count_, sample_offset_, control_offset_, control_count_, count_v_;
  IdVector<PartId, std::uint32_t> piece_offset_;
  std::size_t total_controls_ = 0;
  std::vector<SampleBasis> basis_;
  std::vector<Vec3> original_samples_;
  std::vector<Vec3> piece_samples_;
  IdVector<ContactId, ContactRods> contacts_;
  IdVector<PartId, std::vector<ContactId>> contacts_of_;
  IdVector<PartId, std::vector<PartId>> neighbours_;
  std::vector<Vec3> units_;
  IdVector<SearchGroupId, SearchGroup> groups_;
  IdVector<PartId, SearchGroupId> group_of_;
  std::vector<SearchGroupId> order_;
  IdVector<PartId, double> part_volume_;
  int mirror_axis_ = -1;
};

}  // namespace topomorph
