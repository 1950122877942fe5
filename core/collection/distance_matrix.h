// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the n × n distance matrix of a shape collection (thesis §3.6.1 "correspondence
// distance", §5.2 "distance matrix D_n×n"), with missing entries.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace topomorph {

/// How a missing (NaN) distance enters an analysis that needs every pair (medoids, k-medoids,
/// shape clusters, the embedding). Retrieval scores and bridge paths skip missing pairs instead.
enum class MissingDistance {
  /// The missing distance counts as the largest finite off-diagonal distance of the matrix: a failed
  /// pair makes its shapes look as far apart as anything measured, so it never favours them. Default.
  LargestFinite,
  /// Any missing pair is an error (InvalidInput naming the first one, in row-major order).
  Reject,
};

/// How the two directed values of a pair become one symmetric value.
enum class Symmetrization {
  Min,   ///< the lower of the two (the lower directed energy: the code's distance). Default.
  Max,   ///< the higher of the two
  Mean,  ///< their mean
};

/// Distances between n shapes, row-major: entry (i, j) is the distance from shape i to shape j, which
/// may differ from (j, i) (directed energies). NaN marks a missing pair (not computed or failed); the
/// diagonal is 0. Every stored value is finite and ≥ 0 or NaN. A plain value (n² doubles: 0.8 GB at
/// n = 10⁴); algorithms read it in place and never copy it.
class DistanceMatrix {
 public:
  DistanceMatrix() = default;
  /// n × n with every off-diagonal entry missing.
  explicit DistanceMatrix(std::size_t n);
  /// From n × n row-major values (NaN = missing); diagonal entries must be 0 or NaN (stored as 0).
  /// \throw InvalidInput when values.size() != n², or naming (i, j) of a negative or infinite entry or
  ///        of a non-zero diagonal entry.
  DistanceMatrix(std::size_t n, std::vector<double> values);

  [[nodiscard]] std::size_t size() const { return n_; }
  /// Entry (i, j). \pre i, j < size() (asserted)
  [[nodiscard]] double operator()(std::size_t i, std::size_t j) const;
  [[nodiscard]] bool is_missing(std::size_t i, std::size_t j) const;
  /// Sets entry (i, j), i ≠ j; NaN marks it missing. \throw InvalidInput naming (i, j) when out of
  /// range, on the diagonal, negative or infinite.
  void set(std::size_t i, std::size_t j, double value);
  /// Sets (i, j) and (j, i) alike. \throw as set()
  void set_symmetric(std::size_t i, std::size_t j, double value);
  /// The n² values, row-major.
  [[nodiscard]] const std::vector<double>& values() const { return values_; }

  /// Off-diagonal entries that are missing (each ordered pair counted once).
  [[nodiscard]] std::size_t missing_count() const;
  /// Largest finite off-diagonal entry; nullopt when there is none.
  [[nodiscard]] std::optional<double> largest_finite() const;
  /// The first (i, j) in row-major order with (i, j) ≠ (j, i) (a missing entry differs from a present
  /// one, two missing entries are equal); nullopt when the matrix is symmetric.
  [[nodiscard]] std::optional<std::pair<std::size_t, std::size_t>> first_asymmetry() const;

  bool operator==(const DistanceMatrix&) const = default;

 private:
  std::size_t n_ = 0;
  std::vector<double> values_;
};

/// The symmetric view of a directed matrix: (i, j) and (j, i) both become rule((i, j), (j, i)); when
/// only one of the two is present it is used, when both are missing the pair stays missing.
[[nodiscard]] DistanceMatrix symmetrized(const DistanceMatrix& directed, Symmetrization rule = Symmetrization::Min);

/// The value a missing entry of `d` counts as under `policy` (see MissingDistance); 0 when n < 2 or
/// nothing is missing. \throw InvalidInput with Reject naming the first missing pair, or with
/// LargestFinite when entries are missing and no off-diagonal entry is finite.
[[nodiscard]] double missing_fill(const DistanceMatrix& d, MissingDistance policy);

/// Throws InvalidInput naming `what` and the first asymmetric pair unless `d` is symmetric.
void require_symmetric(const DistanceMatrix& d, const char* what);

}  // namespace topomorph
