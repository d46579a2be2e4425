// SPDX-License-Identifier: GPL-3.0-or-later
// Reproducible random variates for the mannequin's seeded variation: std::mt19937_64 (its
// output sequence is fixed by the C++ standard) and a Box–Muller normal written here, because
// std::normal_distribution differs between standard libraries.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace exofit::mannequin::detail {

// Independent streams of one seed: stream k of seed s starts from splitmix64(s + k).
class SeededNormal {
 public:
  SeededNormal(std::uint64_t seed, std::uint64_t stream) : engine_(mix(seed + stream)) {}

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Standard normal variate, redrawn until |z| ≤ limit.
  double truncatedNormal(double limit) {
    for (;;) {
      const double u1 = 1.0 - uniform();  // (0, 1]
      const double u2 = uniform();
      const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
      if (std::abs(z) <= limit) return z;
    }
  }

 private:
  static std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  std::mt19937_64 engine_;
};

// Stream numbers, one per kind of variation.
inline constexpr std::uint64_t kAnthropometryStream = 1;
inline constexpr std::uint64_t kShapeStream = 2;

}  // namespace exofit::mannequin::detail
