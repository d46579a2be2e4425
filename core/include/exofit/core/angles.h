// SPDX-License-Identifier: GPL-3.0-or-later
// Angles: radians inside the code, degrees at every interface a person sees.
#pragma once

#include <numbers>

namespace exofit {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180.0;  // one degree in radians: 35 * kDeg

// Degrees → radians.
constexpr double radians(double degrees) { return degrees * (kPi / 180.0); }

// Radians → degrees.
constexpr double degrees(double radians) { return radians * (180.0 / kPi); }

// `angleRad` wrapped into (−π, π].
double wrapAngle(double angleRad);

}  // namespace exofit
