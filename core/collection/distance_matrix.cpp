// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the distance matrix of a shape collection.
#include "core/collection/distance_matrix.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

std::string pair_name(std::size_t i, std::size_t j) { return "(" + std::to_string(i) + ", " + std::to_string(j) + ")"; }

void check_entry(std::size_t i, std::size_t j, double value) {
  if (std::isnan(value)) return;
  if (std::isinf(value))
    throw InvalidInput("distance matrix: entry " + pair_name(i, j) + " is infinite (use NaN for a missing pair)");
  if (value < 0.0)
    throw InvalidInput("distance matrix: entry " + pair_name(i, j) + " is negative (" + std::to_string(value) + ")");
}

// Two entries are the same when both are missing or both equal.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace

DistanceMatrix::DistanceMatrix(std::size_t n) : n_(n), values_(n * n, std::numeric_limits<double>::quiet_NaN()) {
  for (std::size_t i = 0; i < n; ++i) values_[i * n + i] = 0.0;
}

DistanceMatrix::DistanceMatrix(std::size_t n, std::vector<double> values) : n_(n), values_(std::move(values)) {
  if (values_.size() != n * n)
    throw InvalidInput("distance matrix: " + std::to_string(values_.size()) + " values for " + std::to_string(n) + " × " +
                       std::to_string(n) + " entries");
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      double& v = values_[i * n + j];
      if (i == j) {
        if (!std::isnan(v) && v != 0.0)
          throw InvalidInput("distance matrix: diagonal entry " + pair_name(i, i) + " is " + std::to_string(v) + ", not 0");
        v = 0.0;
      } else {
        check_entry(i, j, v);
      }
    }
}

double DistanceMatrix::operator()(std::size_t i, std::size_t j) const {
  assert(i < n_ && j < n_ && "distance matrix index out of range");
  return values_[i * n_ + j];
}

bool DistanceMatrix::is_missing(std::size_t i, std::size_t j) const { return std::isnan((*this)(i, j)); }

void DistanceMatrix::set(std::size_t i, std::size_t j, double value) {
  if (i >= n_ || j >= n_)
    throw InvalidInput("distance matrix: entry " + pair_name(i, j) + " outside " + std::to_string(n_) + " shapes");
  if (i == j) throw InvalidInput("distance matrix: cannot set diagonal entry " + pair_name(i, j));
  check_entry(i, j, value);
  values_[i * n_ + j] = value;
}

void DistanceMatrix::set_symmetric(std::size_t i, std::size_t j, double value) {
  set(i, j, value);
  set(j, i, value);
}

std::size_t DistanceMatrix::missing_count() const {
  return static_cast<std::size_t>(std::count_if(values_.begin(), values_.end(), [](double v) { return std::isnan(v); }));
}

std::optional<double> DistanceMatrix::largest_finite() const {
  std::optional<double> best;
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = 0; j < n_; ++j) {
      const double v = values_[i * n_ + j];
      if (i != j && !std::isnan(v) && (!best || v > *best)) best = v;
    }
  return best;
}

std::optional<std::pair<std::size_t, std::size_t>> DistanceMatrix::first_asymmetry() const {
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = i + 1; j < n_; ++j)
      if (!same(values_[i * n_ + j], values_[j * n_ + i])) return std::pair{i, j};
  return std::nullopt;
}

DistanceMatrix symmetrized(const DistanceMatrix& directed, Symmetrization rule) {
  const std::size_t n = directed.size();
  DistanceMatrix out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double a = directed(i, j), b = directed(j, i);
      double v = std::numeric_limits<double>::quiet_NaN();
      if (std::isnan(a))
        v = b;
      else if (std::isnan(b))
        v = a;
      else if (rule == Symmetrization::Min)
        v = std::min(a, b);
      else if (rule == Symmetrization::Max)
        v = std::max(a, b);
      else
        v = 0.5 * (a + b);
      out.set_symmetric(i, j, v);
    }
  return out;
}

double missing_fill(const DistanceMatrix& d, MissingDistance policy) {
  const std::size_t n = d.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (!d.is_missing(i, j)) continue;
      if (policy == MissingDistance::Reject)
        throw InvalidInput("distance matrix: pair " + pair_name(i, j) + " is missing (MissingDistance::Reject)");
      const std::optional<double> largest = d.largest_finite();
      if (!largest) throw InvalidInput("distance matrix: every off-diagonal pair is missing; nothing to fill them with");
      return *largest;
    }
  return 0.0;
}

void require_symmetric(const DistanceMatrix& d, const char* what) {
  if (const auto at = d.first_asymmetry())
    throw InvalidInput(std::string(what) + ": the distance matrix is not symmetric at " + pair_name(at->first, at->second) +
                       " (" + std::to_string(d(at->first, at->second)) + " vs " + std::to_string(d(at->second, at->first)) +
                       "); pass symmetrized(d)");
}

}  // namespace topomorph
