// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: classical (Torgerson 1952) multidimensional scaling of a distance matrix into the plane
// (thesis §5.2: "we embed this shape collection using multidimensional scaling (MDS) into a 2D
// space"), and the embedding's Kruskal stress-1.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/collection/distance_matrix.h"
#include "core/common/math.h"

namespace topomorph {

struct MdsOptions {
  /// Krylov block size: eigenvalues of multiplicity up to this are found (a regular configuration
  /// has a double top eigenvalue), and it oversamples the two wanted pairs.
  std::size_t block_size = 4;
  std::size_t max_basis = 96;       ///< Krylov basis size before an explicit restart from the Ritz vectors
  std::size_t max_products = 4000;  ///< operator applications (one per vector) before giving up converging
  double tolerance = 1e-9;          ///< ‖B u − θ u‖ ≤ tolerance · |θ₁| for both wanted Ritz pairs
  std::uint64_t seed = 0x6d6473;    ///< seed of the start block (the result does not depend on it beyond the tolerance)
  MissingDistance missing = MissingDistance::LargestFinite;
};

struct MdsResult {
  std::vector<Vec2> points;  ///< per shape, its 2-D position (same units as the distances)
  /// The two largest eigenvalues θ₁ ≥ θ₂ of B = −½ J D⁽²⁾ J on the space orthogonal to the constant
  /// vector (B's null vector, which carries no configuration); a coordinate whose eigenvalue is ≤ 0
  /// is 0 (the distances hold no Euclidean spread along it).
  std::array<double, 2> eigenvalues{0.0, 0.0};
  std::array<double, 2> residuals{0.0, 0.0};  ///< ‖B u − θ u‖ of the two Ritz pairs
  std::size_t products = 0;                   ///< operator applications (vectors) used
  std::size_t restarts = 0;
  bool converged = false;
};

/// Classical MDS: the double-centred matrix B = −½ J D⁽²⁾ J (D⁽²⁾ the entrywise squared distances,
/// J = I − 11ᵀ/n) is never formed; its top two eigenpairs come from a block Krylov (block Lanczos)
/// iteration with full reorthogonalisation, Rayleigh–Ritz extraction and explicit restarts (Golub &
/// Underwood 1977; Golub & Van Loan, "Matrix Computations", §10.3), each operator application one
/// pass over d (O(n²) time, O(n · max_basis) memory). Shape i sits at (√θ₁ u₁ᵢ, √θ₂ u₂ᵢ); each
/// eigenvector's sign is fixed so that its largest-magnitude entry (lowest index on ties) is
/// positive. Deterministic for a given seed.
/// \param d  n × n symmetric distances, n ≥ 1; missing pairs enter as `missing` says
/// \throw InvalidInput when d is not symmetric, a pair is missing under Reject, or block_size = 0
///        or max_basis < 2 · block_size
[[nodiscard]] MdsResult embed_mds(const DistanceMatrix& d, const MdsOptions& options = {});

/// Kruskal's stress-1 (Kruskal 1964, "Multidimensional scaling by optimizing goodness of fit to a
/// nonmetric hypothesis", Eq. for S): sqrt(Σ_{i<j} (‖xᵢ − xⱼ‖ − δᵢⱼ)² / Σ_{i<j} ‖xᵢ − xⱼ‖²), with the
/// input distances as the disparities δ (metric MDS) and the denominator the embedding's own
/// distances; missing pairs are left out of both sums. 0 for a perfect fit; 0 when every embedded
/// distance is 0 and so is every δ, +∞ when only the embedded ones are.
/// \param d  n × n symmetric distances;  points  n positions
/// \throw InvalidInput when points.size() != d.size() or d is not symmetric
[[nodiscard]] double kruskal_stress(const DistanceMatrix& d, const std::vector<Vec2>& points);

}  // namespace topomorph
