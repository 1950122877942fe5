// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: PAM BUILD + FastPAM1 SWAP.
#include "core/collection/k_medoids.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance with missing pairs replaced by the fill value, read in place (never a copy of the matrix).
struct FilledDistance {
  const DistanceMatrix& d;
  double fill;
  double operator()(std::size_t i, std::size_t j) const {
    const double v = d(i, j);
    return std::isnan(v) ? fill : v;
  }
};

// Each shape's nearest and second-nearest medoid (slot index and distances).
struct Nearest {
  std::vector<std::size_t> slot;
  std::vector<double> first, second;
};

Nearest nearest_medoids(const FilledDistance& dist, const std::vector<std::size_t>& medoids, std::size_t n) {
  Nearest out{std::vector<std::size_t>(n, 0), std::vector<double>(n, kInf), std::vector<double>(n, kInf)};
  for (std::size_t o = 0; o < n; ++o)
    for (std::size_t s = 0; s < medoids.size(); ++s) {
      const double v = dist(medoids[s], o);
      if (v < out.first[o]) {
        out.second[o] = out.first[o];
        out.first[o] = v;
        out.slot[o] = s;
      } else if (v < out.second[o]) {
        out.second[o] = v;
      }
    }
  return out;
}

double total(const Nearest& near) {
  double sum = 0.0;
  for (double v : near.first) sum += v;
  return sum;
}

// BUILD: the shape of least distance sum, then greedily the shape whose addition lowers the total most.
std::vector<std::size_t> build(const FilledDistance& dist, std::size_t n, std::size_t k) {
  std::vector<std::size_t> medoids;
  std::vector<bool> chosen(n, false);
  std::vector<double> nearest(n, kInf);
  for (std::size_t added = 0; added < k; ++added) {
    std::size_t best = n;
    double best_value = kInf;
    for (std::size_t x = 0; x < n; ++x) {
      if (chosen[x]) continue;
      double value = 0.0;  // first medoid: the distance sum; later ones: the change of the total
      for (std::size_t o = 0; o < n; ++o) value += added == 0 ? dist(x, o) : std::min(dist(x, o) - nearest[o], 0.0);
      if (value < best_value) {
        best_value = value;
        best = x;
      }
    }
    chosen[best] = true;
    medoids.push_back(best);
    for (std::size_t o = 0; o < n; ++o) nearest[o] = std::min(nearest[o], dist(best, o));
  }
  return medoids;
}

}  // namespace

KMedoidsResult k_medoids(const DistanceMatrix& d, const KMedoidsOptions& options) {
  const std::size_t n = d.size();
  const std::size_t k = options.k;
  TOPOMORPH_CHECK(k >= 1 && k <= n, "k_medoids: k = " + std::to_string(k) + " outside [1, " + std::to_string(n) + "]");
  require_symmetric(d, "k_medoids");
  const FilledDistance dist{d, missing_fill(d, options.missing)};

  KMedoidsResult out;
  std::vector<std::size_t> medoids = build(dist, n, k);
  std::vector<bool> is_medoid(n, false);
  for (std::size_t m : medoids) is_medoid[m] = true;
  Nearest near = nearest_medoids(dist, medoids, n);
  out.build_cost = total(near);
  double cost = out.build_cost;

  // SWAP with the FastPAM1 evaluation. Removing medoid slot i and adding x changes shape o's distance
  // by min(d_ox − d_n, 0) when i is not its nearest medoid, and by min(d_ox, d_s) − d_n when it is
  // (d_n, d_s: nearest and second-nearest medoid distance). The first term is shared by every i;
  // the per-slot correction collects the difference, so one pass over o serves all k slots.
  std::vector<double> slot_change(k);
  while (out.swaps < options.max_swaps) {
    double best_change = 0.0;
    std::size_t best_slot = k, best_x = n;
    for (std::size_t x = 0; x < n; ++x) {
      if (is_medoid[x]) continue;
      double shared = 0.0;
      std::fill(slot_change.begin(), slot_change.end(), 0.0);
      for (std::size_t o = 0; o < n; ++o) {
        const double dox = dist(x, o);  // d is symmetric; row x is contiguous in memory
        const double dn = near.first[o];
        if (dox < dn)
          shared += dox - dn;  // o moves to x whichever medoid leaves; no correction (min(d_ox, d_s) = d_ox)
        else
          slot_change[near.slot[o]] += std::min(dox, near.second[o]) - dn;
      }
      for (std::size_t s = 0; s < k; ++s) {
        const double change = shared + slot_change[s];
        if (change < best_change) {
          best_change = change;
          best_slot = s;
          best_x = x;
        }
      }
    }
    if (best_x == n || best_change >= -1e-12 * cost) {
      out.converged = true;
      break;
    }
    is_medoid[medoids[best_slot]] = false;
    is_medoid[best_x] = true;
    medoids[best_slot] = best_x;
    near = nearest_medoids(dist, medoids, n);
    cost = total(near);
    ++out.swaps;
  }

  std::sort(medoids.begin(), medoids.end());
  near = nearest_medoids(dist, medoids, n);
  out.medoids = medoids;
  out.assignment = near.slot;
  out.cost = total(near);
  return out;
}

}  // namespace topomorph
