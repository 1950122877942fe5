// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: contacts between parts from the proximity of their meshes (thesis §4.4.1: "node
// connections are implied from geometric connectivities ... we store the contact points, i.e., the
// closest points on the two parts").
#pragma once

#include <cstddef>
#include <vector>

#include "core/common/ids.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

struct DetectContactsOptions {
  /// Meshes touch where they come within this fraction of the shape's bounding-box diagonal
  /// (or overlap). 0.005 is 6 mm on a 1.2 m chair.
  double tolerance = 0.005;
  /// Touching places of one pair farther apart than this many tolerances (and than three sample
  /// spacings of either part) are separate contacts (a sled runner on a seat at both ends).
  double split_distance = 8.0;
  /// A sheet–sheet contact whose touching region is at least this fraction of the smaller sheet's
  /// longest extent is a LINE contact (a seam), otherwise a POINT.
  double line_fraction = 0.3;
  std::size_t line_points = 5;            ///< coordinates along a LINE contact
  std::size_t max_contacts_per_pair = 4;  ///< the largest touching places win
  /// Drop a touching place that lies entirely inside a third part (spokes crossing inside a hub
  /// touch each other but are joined through the hub).
  bool drop_hidden = true;
  /// At a joint of three or more parts, drop the touch of two curves of one symmetry group at an
  /// end of each, where both touch a third part (drop_sibling_joints).
  bool reduce_joints = true;
};

/// Contacts between every two parts whose meshes come within the tolerance. Each touching place
/// (samples of either part within the tolerance of, or inside, the other's mesh, split into places
/// by single linkage at split_distance tolerances) becomes one contact named "A : B" (a = the lower
/// part id) — except places entirely inside a third part (drop_hidden). Its coordinates are the
/// closest points of each part's abstraction to the place's centre; LINE contacts (sheet–sheet
/// seams) carry line_points coordinates per side along the seam.
/// Contacts are ordered by (a, b), then by the place's lowest sample.
/// \param graph    parts with abstractions and meshes (Part::mesh set, ≥ 1 face each)
/// \param samples  per part, points on its surface (vertices and area samples), metres
/// \param diagonal the shape's bounding-box diagonal, metres (> 0)
/// \throw InvalidInput when a part has no mesh or sizes disagree.
[[nodiscard]] std::vector<Contact> detect_contacts(const StructureGraph& graph,
                                                   const IdVector<PartId, std::vector<Vec3>>& samples, double diagonal,
                                                   const DetectContactsOptions& options = {});

/// Removes the contacts between two curves of one symmetry group that meet at an end of each (the
/// outer 15% of their parameter ranges), where both also touch a third part within split_distance
/// tolerances of that joint: two members brushing each other at their common support (star feet at
/// their post, spokes at their hub) are joined through it. Needs graph.groups; contact order kept.
void drop_sibling_joints(StructureGraph& graph, double diagonal, const DetectContactsOptions& options = {});

}  // namespace topomorph
