// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: geometric fitting primitives shared by deform-to-fit and symmetry propagation
// (ALGORITHM-NOTES "Deform-to-fit"). Control grids are u-major spans (count_v = 1 for curves).
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/common/math.h"
#include "core/graph/part.h"

namespace topomorph::detail {

/// Point of a grid at fractional index coordinates (x along u, y along v), clamped to the grid.
[[nodiscard]] Vec3 grid_at(std::span<const Vec3> g, std::size_t su, std::size_t sv, double x, double y);
/// i/(n−1), or 0.5 for n == 1.
[[nodiscard]] double param(std::size_t i, std::size_t n);
/// Mean of the points (origin for none).
[[nodiscard]] Vec3 polyline_centre(std::span<const Vec3> p);
[[nodiscard]] double polyline_length(std::span<const Vec3> p);
/// Control-polygon lengths of a grid along u (middle column) and along v (middle row).
[[nodiscard]] std::pair<double, double> grid_lengths(std::span<const Vec3> g, std::size_t nu, std::size_t nv);
/// True when matching target ends to source ends (centres removed) is cheaper reversed.
[[nodiscard]] bool reversed_ends(const Vec3& sf, const Vec3& sb, const Vec3& sc, const Vec3& tf, const Vec3& tb, const Vec3& tc);
/// Curve → polyline: end matching by proximity, index-parameter resampling into `out` (its size).
void fit_curve(std::span<Vec3> out, std::span<const Vec3> poly);
/// Sheet (nu × nv in `out`) → polyline: every row along the sheet's longer side becomes the polyline.
void fit_sheet_to_curve(std::span<Vec3> out, std::size_t nu, std::size_t nv, std::span<const Vec3> poly);
/// Iso-line of a sheet part at `across` of its shorter side (or of the forced direction), `count` points.
void iso_line(const Part& sheet_part, double across, std::size_t count, std::vector<Vec3>& out, bool force_direction,
              bool along_u_forced);
/// Sheet (nu × nv in `out`) → target grid (mu × mv): normals aligned, best of 8 corner pairings,
/// bilinear resampling. Pairings whose corner distance ties the best (relative 1e-9) are decided by
/// the whole grid's squared displacement, so the fit does not depend on the order of the sheets'
/// (u, v) frames; only exact ties of both keep the first of the enumeration (u flip, v flip, swap).
void fit_sheet(std::span<Vec3> out, std::size_t nu, std::size_t nv, std::span<const Vec3> target, std::size_t mu, std::size_t mv);
/// One instance (current geometry in `controls`) fitted to one target part by kind pair.
void fit_instance(const Part& source_part, std::span<Vec3> controls, const Part& target_part, std::vector<Vec3>& poly);

}  // namespace topomorph::detail
