// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the source shape as a search state deforms it (thesis §3.4.2): control points rewritten
// in place, split parts as extra instances, assignments, and the energy's per-contact caches.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// One geometric copy of a source part: the part itself (its primary instance, index = part id) or
/// a clone / equal-length piece created by a split.
struct PartInstance {
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  PartId part;
  PartId target;               ///< target part this instance was fitted to; invalid while unassigned
  std::uint32_t next = kNone;  ///< next instance of the same part
  std::uint32_t control_offset = 0;
  std::uint32_t sample_offset = 0;
  std::uint16_t piece = 0;        ///< equal-length cut: which piece (original samples of that range)
  std::uint16_t piece_count = 1;  ///< 1 = a whole-part clone
};

/// A deformed copy of a ShapeSamples' geometry. A plain value: copying it into an existing object of
/// the same shape reuses its buffers (no allocation once warm), which is how the search branches.
class DeformedShape {
 public:
  DeformedShape() = default;
  /// Undeformed, nothing assigned, energy caches clean for the undeformed state.
  explicit DeformedShape(const ShapeSamples& shape);

  [[nodiscard]] std::size_t part_count() const { return fixed_.size(); }
  [[nodiscard]] std::size_t instance_count() const { return instances_.size(); }
  [[nodiscard]] const PartInstance& instance(std::uint32_t i) const { return instances_[i]; }
  [[nodiscard]] PartInstance& instance(std::uint32_t i) { return instances_[i]; }
  /// Number of instances of a part (1 unless split).
  [[nodiscard]] std::uint32_t copies(PartId p) const;

  [[nodiscard]] std::span<Vec3> controls(std::uint32_t i, std::size_t count) {
    return {controls_.data() + instances_[i].control_offset, count};
  }
  [[nodiscard]] std::span<const Vec3> controls(std::uint32_t i, std::size_t count) const {
    return {controls_.data() + instances_[i].control_offset, count};
  }
  [[nodiscard]] std::span<Vec3> samples(std::uint32_t i, std::size_t count) {
    return {samples_.data() + instances_[i].sample_offset, count};
  }
  [[nodiscard]] std::span<const Vec3> samples(std::uint32_t i, std::size_t count) const {
    return {samples_.data() + instances_[i].sample_offset, count};
  }
  /// Appends a clone of part p's primary instance (current geometry); returns its index.
  std::uint32_t add_instance(const ShapeSamples& shape, PartId p);

  /// Marks p's geometry as changed: its samples and the rods of its contacts are recomputed at the
  /// next incremental evaluation.
  void mark_moved(PartId p) { moved_[p] = 1; }
  [[nodiscard]] bool is_moved(PartId p) const { return moved_[p] != 0; }
  [[nodiscard]] bool is_fixed(PartId p) const { return fixed_[p] != 0; }
  void set_fixed(PartId p) { fixed_[p] = 1; }

  /// Target group of a source group (invalid while unassigned).
  [[nodiscard]] SearchGroupId group_target(SearchGroupId g) const { return group_target_[g]; }
  void set_group_target(SearchGroupId g, SearchGroupId t) { group_target_[g] = t; }
  [[nodiscard]] std::size_t assigned_groups() const;

  // Energy caches (maintained by evaluate_energy; see energy.h).
  IdVector<ContactId, double> rod_similarity;  ///< Σ D² over the contact's rods / (copies_a · copies_b)
  IdVector<ContactId, double> shortest;        ///< d′: shortest current rod
  double energy = 0.0;                         ///< total of the last evaluation

 private:
  std::vector<PartInstance> instances_;
  std::vector<Vec3> controls_;
  std::vector<Vec3> samples_;
  IdVector<PartId, std::uint8_t> fixed_;
  IdVector<PartId, std::uint8_t> moved_;
  IdVector<SearchGroupId, SearchGroupId> group_target_;

 public:
  /// Clears every moved flag (after an incremental evaluation has consumed them).
  void clear_moved() { std::fill(moved_.begin(), moved_.end(), std::uint8_t{0}); }
};

}  // namespace topomorph
