// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the structural graph of a shape (thesis §4.4.1): parts, contacts, symmetry groups.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/ids.h"
#include "core/graph/contact.h"
#include "core/graph/part.h"
#include "core/graph/symmetry_group.h"

namespace topomorph {

/// Parts, contacts and symmetry groups, addressed by typed ids. A plain value: copy it to deform a
/// copy; safe to read from many threads at once.
///
/// Queries assume a valid graph (validate() returns nothing): readers validate before returning.
class StructureGraph {
 public:
  std::string name;  ///< shape name (usually the file stem)
  IdVector<PartId, Part> parts;
  IdVector<ContactId, Contact> contacts;
  IdVector<GroupId, SymmetryGroup> groups;

  [[nodiscard]] std::size_t part_count() const { return parts.size(); }
  /// Id of the part with this name. Throws NotFound naming the shape and the name.
  [[nodiscard]] PartId part_id(std::string_view part_name) const;
  [[nodiscard]] std::optional<PartId> find_part(std::string_view part_name) const;
  /// Distinct parts in contact with p, in ascending id order.
  [[nodiscard]] std::vector<PartId> neighbours(PartId p) const;
  /// Contacts touching p, in ascending id order.
  [[nodiscard]] std::vector<ContactId> contacts_of(PartId p) const;
  /// Connected components of the contact graph, each sorted, ordered by their smallest id.
  [[nodiscard]] std::vector<std::vector<PartId>> connected_components() const;
  /// The group p belongs to, if any (the first such group).
  [[nodiscard]] std::optional<GroupId> group_of(PartId p) const;
  /// Box of all parts' control points (empty box for an empty graph).
  [[nodiscard]] Box3 bounding_box() const;
  /// Extent along z (the up axis) of the bounding box; 0 for an empty graph.
  [[nodiscard]] double height() const;
  /// Applies an affine map to every part and every group generator.
  void transform(const Affine3& map);

  bool operator==(const StructureGraph&) const = default;
};

/// Approximate bytes a graph holds (control points, meshes, samples, names, contacts, groups), for
/// memory bounds of caches.
[[nodiscard]] std::size_t graph_memory_bytes(const StructureGraph& graph);

/// The similarity transform that scales `graph` to unit height (z up) and moves the centre of its
/// bounding box's bottom face to the origin. A graph of zero height is scaled by its largest extent
/// instead; an empty or point-like graph gets the identity.
[[nodiscard]] Affine3 normalization_transform(const StructureGraph& graph);

/// A copy of `graph` under normalization_transform().
[[nodiscard]] StructureGraph normalized(const StructureGraph& graph);

/// Estimates each group's kind and generator from its members' geometry, in place
/// (ALGORITHM-NOTES "Symmetry groups"): 2 members → reflection; > 2 → translation when the members
/// line up, else rotation. \pre every member id exists.
void detect_symmetries(StructureGraph& graph);

/// The kind and generator of one member set (see detect_symmetries).
[[nodiscard]] SymmetryGroup detect_symmetry(const StructureGraph& graph, std::vector<PartId> members);

}  // namespace topomorph
