// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: contacts between parts from the proximity of their meshes (thesis §4.4.1: "node
// connections are implied from geometric connectivities ... we store the contact points, i.e., the
// closest points on the two parts").
#pragma once

#include <cstddef>
#include <optional>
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
  /// Drop a touching place of curves A and B that is a near miss at a joint hosted by a third
  /// part C: both A and B touch C within the link distance of the place's centre, the centre lies
  /// inside C's tube or plate (its distance to C's abstraction is at most half C's thickness) and
  /// deeper in C than in A or B (relative to each one's half thickness), and neither A nor B
  /// reaches into the other deeper than near_miss_depth tolerances. A and B are then joined
  /// through C (spokes brushing the axle inside their hub, a stay and a crank meeting at the
  /// bottom bracket, two stays at a dropout); a crank passing through the seat tube at the bottom
  /// bracket interpenetrates it and stays a contact. Thickness: twice the median distance of a
  /// part's samples to its abstraction (a tube's diameter). Only places of two curves are
  /// dropped (a tail fin and stabiliser meeting on the fuselage are joined to each other in the
  /// generated airplanes). C keeps its own contacts with A and B, so the graph stays connected.
  bool drop_implied = true;
  double near_miss_depth = 0.5;
  /// At a joint of three or more parts, drop the touch of two curves of one symmetry group at an
  /// end of each, where both touch a third part (drop_sibling_joints).
  bool reduce_joints = true;
};

/// What became of one touching place of two parts.
enum class PlaceVerdict {
  Contact,  ///< kept: a contact of the graph
  Hidden,   ///< every touching sample lies inside a third part (drop_hidden)
  Implied,  ///< a near miss of two curves at a joint inside a third part (drop_implied)
  Excess,   ///< beyond max_contacts_per_pair
};
[[nodiscard]] const char* to_string(PlaceVerdict verdict);

/// The evidence of one touching place of parts a < b (distances in metres).
struct ContactPlace {
  PartId a, b;
  std::size_t samples = 0;  ///< touching samples of both parts
  std::size_t inside = 0;   ///< of them, inside the other part's (closed) mesh
  double gap = 0.0;         ///< smallest distance of a touching sample to the other mesh (0: one is inside)
  double depth = 0.0;       ///< largest distance of a touching sample inside the other mesh to its surface
  double extent = 0.0;      ///< the place's longest extent (principal axis)
  double smaller = 0.0;     ///< the smaller part's longest bounding-box extent
  Vec3 centre = Vec3::Zero();
  /// A third part that both a and b touch within the link distance of this place's centre, if
  /// any: the one the centre lies deepest in (smallest reach; ties: the lowest id).
  std::optional<PartId> via;
  double thickness_a = 0.0, thickness_b = 0.0, thickness_via = 0.0;  ///< see drop_implied
  /// The centre's distance to each part's abstraction over half its thickness (≤ 1: inside its tube).
  double reach_a = 0.0, reach_b = 0.0, reach_via = 0.0;
  PlaceVerdict verdict = PlaceVerdict::Contact;
};

struct DetectContactsResult {
  std::vector<Contact> contacts;     ///< the kept places, ordered as below
  std::vector<ContactPlace> places;  ///< every touching place found, kept or not, ordered by (a, b)
};

/// Contacts between every two parts whose meshes come within the tolerance. Each touching place
/// (samples of either part within the tolerance of, or inside, the other's mesh, split into places
/// by single linkage at split_distance tolerances) becomes one contact named "A : B" (a = the lower
/// part id) — except places entirely inside a third part (drop_hidden) and near misses of two
/// curves at a joint inside a third part (drop_implied). Its coordinates are the
/// closest points of each part's abstraction to the place's centre; LINE contacts (sheet–sheet
/// seams) carry line_points coordinates per side along the seam.
/// Contacts are ordered by (a, b), then by the place's lowest sample.
/// \param graph    parts with abstractions and meshes (Part::mesh set, ≥ 1 face each)
/// \param samples  per part, points on its surface (vertices and area samples), metres
/// \param diagonal the shape's bounding-box diagonal, metres (> 0)
/// \throw InvalidInput when a part has no mesh or sizes disagree.
[[nodiscard]] DetectContactsResult detect_contacts(const StructureGraph& graph,
                                                   const IdVector<PartId, std::vector<Vec3>>& samples, double diagonal,
                                                   const DetectContactsOptions& options = {});

/// Removes the contacts between two curves of one symmetry group that meet at an end of each (the
/// outer 15% of their parameter ranges), where both also touch a third part within split_distance
/// tolerances of that joint: two members brushing each other at their common support (star feet at
/// their post, spokes at their hub) are joined through it. The support is a part outside their
/// group: members meeting only each other (three equal legs at a tripod's apex) keep their
/// contacts, so the graph stays connected. Needs graph.groups; contact order kept.
void drop_sibling_joints(StructureGraph& graph, double diagonal, const DetectContactsOptions& options = {});

}  // namespace topomorph
