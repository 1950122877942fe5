// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: seeded randomness.
#include "core/common/rng.h"

#include <cmath>
#include <numbers>

namespace topomorph {

double Rng::normal() {
  // 1 - uniform() lies in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace topomorph
