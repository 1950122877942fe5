// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the sheet-or-curve decision for one part (thesis §4.4.1: "a curve skeleton if the part
// is more tubular than disk-like or a 2D sheet otherwise").
#pragma once

#include <vector>

#include "core/graph/part.h"
#include "core/ingest/curve_path.h"

namespace topomorph {

struct ClassifyPartOptions {
  /// A part is a sheet when its cross-sections across its middle path are, at the median, at least
  /// this many times as wide as they are thick (a tube or a square bar is about 1; the authors'
  /// chair bars 1.3–1.9; plates, panels and slats 2.5 and up).
  double sheet_aspect = 2.5;
  std::size_t stations = 24;    ///< cross-sections along the path (the outer 15% at each end skipped)
  std::size_t min_samples = 6;  ///< samples a cross-section needs to count
};

/// The measured cross-sections of a part.
struct PartShapeMeasure {
  double aspect = 0.0;       ///< median width / thickness of the cross-sections (≥ 1)
  double width = 0.0;        ///< median width (larger extent) of the cross-sections, metres
  double thickness = 0.0;    ///< median thickness (smaller extent), metres
  std::size_t sections = 0;  ///< cross-sections that counted
};

/// Cuts the samples (N × 3, metres; vertices and surface samples of the part) into cross-sections
/// along `path` — each sample goes to its nearest of `stations` evenly spaced path points — and
/// measures each section's extents in the plane across the path (principal axes of the section).
/// A path without length gives the samples' own principal extents (second / third).
[[nodiscard]] PartShapeMeasure measure_cross_sections(const std::vector<Vec3>& samples, const CurvePath& path,
                                                      const ClassifyPartOptions& options = {});

/// The same measure from the samples' principal extents (width = second, thickness = third, one
/// section): the cross-section of a straight part, and the measure used with the principal-axis
/// path, whose axis is arbitrary in a near-square plate (a diagonal cut would halve its width).
[[nodiscard]] PartShapeMeasure measure_principal_extents(const std::vector<Vec3>& samples);

/// Sheet when measure.aspect ≥ options.sheet_aspect, else curve.
[[nodiscard]] PartKind classify_part(const PartShapeMeasure& measure, const ClassifyPartOptions& options = {});

}  // namespace topomorph
