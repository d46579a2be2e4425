// SPDX-License-Identifier: GPL-3.0-or-later
// Point clouds with closed-form volumes for the workspace tests: uniform samples of a ball or
// a solid torus, optionally with their boundary sampled at the same spacing (a swept
// workspace contains its boundary; a recording does not).
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include "exofit/core/mesh.h"

namespace exofit::test {

enum class Boundary { Sampled, NotSampled };

inline double ballVolume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
inline double torusVolume(double major, double minor) {
  return 2.0 * std::numbers::pi * std::numbers::pi * major * minor * minor;
}
// Volume of the intersection of two balls of radius r whose centres are d apart (d < 2r).
inline double lensVolume(double r, double d) {
  return std::numbers::pi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;
}

// n points uniform in the ball (centre, r) plus, with Boundary::Sampled, points uniform on
// its sphere at the interior spacing (V/n)^(1/3).
inline Vertices sampleBall(long n, double r, Boundary boundary,
                           Eigen::Vector3d centre = Eigen::Vector3d::Zero(), uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uniform;
  const double spacing = std::cbrt(ballVolume(r) / static_cast<double>(n));
  const long onSurface =
      boundary == Boundary::Sampled
          ? static_cast<long>(4.0 * std::numbers::pi * r * r / (spacing * spacing))
          : 0;
  Vertices p(n + onSurface, 3);
  for (long i = 0; i < n + onSurface; ++i) {
    Eigen::Vector3d v(gauss(rng), gauss(rng), gauss(rng));
    v.normalize();
    v *= i < n ? r * std::cbrt(uniform(rng)) : r;
    p.row(i) = (centre + v).transpose();
  }
  return p;
}

// n points uniform in the solid torus (major radius R about z, minor radius a) plus, with
// Boundary::Sampled, points uniform on its surface at the interior spacing.
inline Vertices sampleTorus(long n, double major, double minor, Boundary boundary,
                            uint64_t seed = 2) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform;
  const double spacing = std::cbrt(torusVolume(major, minor) / static_cast<double>(n));
  const double area = 4.0 * std::numbers::pi * std::numbers::pi * major * minor;
  const long onSurface =
      boundary == Boundary::Sampled ? static_cast<long>(area / (spacing * spacing)) : 0;
  Vertices p(n + onSurface, 3);
  long i = 0;
  const double outer = major + minor;
  while (i < n) {
    const Eigen::Vector3d q(outer * (2 * uniform(rng) - 1), outer * (2 * uniform(rng) - 1),
                            minor * (2 * uniform(rng) - 1));
    const double ring = std::hypot(q.x(), q.y()) - major;
    if (ring * ring + q.z() * q.z() <= minor * minor) p.row(i++) = q.transpose();
  }
  while (i < n + onSurface) {
    // Area element (R + a cos v) du dv: accept v with that weight.
    const double u = 2 * std::numbers::pi * uniform(rng), v = 2 * std::numbers::pi * uniform(rng);
    if (uniform(rng) * (major + minor) > major + minor * std::cos(v)) continue;
    const double w = major + minor * std::cos(v);
    p.row(i++) << w * std::cos(u), w * std::sin(u), minor * std::sin(v);
  }
  return p;
}

}  // namespace exofit::test
