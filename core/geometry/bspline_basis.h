// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: clamped uniform B-spline bases, as the original TopoBlender builds them.
#pragma once

#include <array>
#include <cstddef>

namespace topomorph {

/// Non-zero basis functions of a clamped uniform B-spline at one parameter, with first derivatives.
/// Knots for n controls and degree p: p+1 zeros, i/(n-p) for i = 1..n-p-1, p+1 ones; domain [0,1].
struct BasisAtParameter {
  std::size_t first = 0;               ///< index of the first control point with a non-zero weight
  std::size_t count = 0;               ///< number of non-zero weights (degree + 1)
  std::array<double, 4> weight{};      ///< N_{first+k}(u), sums to 1
  std::array<double, 4> derivative{};  ///< dN_{first+k}/du
};

/// Degree used for n control points: cubic when possible, lower when there are too few (n >= 1).
[[nodiscard]] constexpr int spline_degree(std::size_t n_controls) {
  return n_controls >= 4 ? 3 : static_cast<int>(n_controls) - 1;
}

/// The non-zero weights of clamped_basis(n, u) without its derivatives: what point evaluation
/// needs, at about half the cost.
struct BasisValues {
  std::size_t first = 0;           ///< index of the first control point with a non-zero weight
  std::size_t count = 0;           ///< number of non-zero weights (degree + 1)
  std::array<double, 4> weight{};  ///< N_{first+k}(u), sums to 1; the same doubles as clamped_basis
};

/// Evaluates the clamped uniform basis at u (clamped to [0,1]).
/// \pre n_controls >= 1.
[[nodiscard]] BasisAtParameter clamped_basis(std::size_t n_controls, double u);

/// clamped_basis's weights alone. \pre n_controls >= 1.
[[nodiscard]] BasisValues clamped_basis_values(std::size_t n_controls, double u);

}  // namespace topomorph
