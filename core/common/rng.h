// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: seeded randomness. Every random choice derives from (run seed, task id), never from a
// process-global generator, so results do not depend on thread or rank count.
#pragma once

#include <cstdint>
#include <string_view>

namespace topomorph {

/// SplitMix64 finaliser: a bijective 64-bit mix (Steele et al. 2014).
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// The seed of one task: a pure function of the run seed and the task's id.
[[nodiscard]] constexpr std::uint64_t task_seed(std::uint64_t run_seed, std::uint64_t task_id) {
  return mix64(mix64(run_seed) ^ (task_id * 0xd1b54a32d192ed03ULL));
}

/// A stable 64-bit hash of a string (FNV-1a), for seeding from names.
[[nodiscard]] constexpr std::uint64_t stable_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// A small, fast, fully specified generator (xoshiro256**), so sequences are identical on every
/// platform and standard library; std distributions are not, so draw through the members below.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& s : state_) {
      seed = mix64(seed);
      s = seed;
    }
  }

  /// Next raw 64-bit value.
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive); lo <= hi.
  int uniform_int(int lo, int hi) {
    const auto span = static_cast<std::uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(next() % span);
  }
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Standard normal via Box-Muller (one value per call; deterministic).
  double normal();

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4]{};
};

}  // namespace topomorph
