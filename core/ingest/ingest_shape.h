// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a segmented shape (one mesh per part) turned into a structure graph (thesis §4.4.1):
// each part abstracted as a curve or a sheet, contacts from mesh proximity, symmetry groups.
#pragma once

#include <string>
#include <vector>

#include "core/geometry/cgal/skeletonize.h"
#include "core/graph/structure_graph.h"
#include "core/graph/validate.h"
#include "core/ingest/classify_part.h"
#include "core/ingest/detect_contacts.h"
#include "core/ingest/detect_groups.h"
#include "core/ingest/fit_curve.h"
#include "core/ingest/fit_sheet.h"
#include "core/ingest/part_mesh.h"

namespace topomorph {

/// Which axis of the input points up; topomorph's frame is z-up.
enum class UpAxis { Z, Y };

/// The map from input coordinates to topomorph's (z up, metres): a uniform scale, then for y-up
/// input a quarter turn about x taking +y to +z (and +z to −y). \pre scale > 0 and finite.
[[nodiscard]] Affine3 input_transform(UpAxis up, double scale);

/// Every parameter of ingestion, with the defaults documented field by field.
struct IngestOptions {
  ClassifyPartOptions classify;
  FitCurveOptions curve;
  FitSheetOptions sheet;       ///< control_spacing is set per shape from sheet_spacing
  double sheet_spacing = 0.1;  ///< sheet control spacing as a fraction of the shape's diagonal
  /// Sheet signs away from the shape's box centre (FitSheetOptions::outward_from) where a sheet's
  /// centre lies more than this fraction of the diagonal from it; ≤ 0: world signs only (ablation
  /// `bench ingest --sheet-outward 0`). 0.02 lowers the held-out airplane GeoTopo loss (seeds 7,
  /// 13) and leaves chair, table, bed and velocipede unchanged on seeds 2026, 7, 11 and 13.
  double sheet_outward = 0.02;
  DetectContactsOptions contacts;
  DetectGroupsOptions groups;
  SkeletonizeOptions skeleton;
  /// Area-proportional samples per part used by the decisions, beyond (at most as many of) its
  /// vertices.
  std::size_t samples = 400;
  /// Samples stored on each part (Part::surface_samples), as storage::read_shape does.
  std::size_t surface_samples = 256;
  bool use_skeleton = true;  ///< false: the principal-axis path for every curve (no CGAL skeleton)
  /// Keep parts that touch nothing (or a separate piece of the shape): the graph is returned with
  /// an issue naming each, instead of an error.
  bool allow_disconnected = false;
};

/// How a part's middle path was found.
enum class PathMethod { Skeleton, SkeletonLoop, PrincipalAxis };
[[nodiscard]] const char* to_string(PathMethod method);

/// What was decided for one part, and why.
struct PartReport {
  std::string name;
  PartKind kind = PartKind::Curve;
  PartShapeMeasure measure;  ///< the cross-sections that decided the kind
  PathMethod path = PathMethod::Skeleton;
  std::string fallback;      ///< why the skeleton was not used (empty when it was)
  double path_length = 0.0;  ///< metres
  bool closed_manifold = false;
};

struct IngestResult {
  StructureGraph graph;                 ///< parts in input order, with meshes (mesh_path left empty)
  std::vector<PartReport> parts;        ///< one per part, same order
  std::vector<ValidationIssue> issues;  ///< loose parts (only with allow_disconnected)
  /// Every touching place detect_contacts found, with its evidence and verdict (before
  /// drop_sibling_joints).
  std::vector<ContactPlace> contact_places;
};

/// Abstracts a segmented shape. Per part (meshes already in topomorph's frame):
/// 1. checks the mesh (unusable_reason) and samples it;
/// 2. finds its middle path: the longest path (or loop) of its mean-curvature-flow skeleton when
///    the mesh is closed and manifold and the skeleton spans at least half of the part's longest
///    extent; otherwise — open, non-manifold or coarse meshes (an 8-vertex box contracts to a
///    point) — the principal-axis slab path; then lengthens the ends to the part's tips;
/// 3. classifies it by its cross-sections along that path (classify_part; with the principal-axis
///    path, by the principal extents);
/// 4. fits a curve to the path (fit_curve) or a sheet over the samples (fit_sheet, controls spaced
///    sheet_spacing × the shape's diagonal).
/// Then contacts (detect_contacts) and symmetry groups (detect_groups) over all parts, and the
/// contacts of group members brushing each other at a common support dropped (drop_sibling_joints).
/// \param name   the shape's name (graph.name)
/// \param parts  ≥ 1 named meshes; names must be unique and non-empty
/// \throw InvalidInput naming the part and its source: no parts, an empty, non-finite or degenerate
/// mesh, a repeated or empty name; and, unless allow_disconnected, parts that touch nothing or lie
/// apart from the largest connected piece (all of them named).
[[nodiscard]] IngestResult ingest_shape(const std::string& name, const std::vector<PartMesh>& parts,
                                        const IngestOptions& options = {});

}  // namespace topomorph
