// SPDX-License-Identifier: GPL-3.0-or-later
// Number formatting for error and flag messages (internal; kinematics depends on Eigen only).
#pragma once

#include <cstdio>
#include <string>

namespace exofit::kinematics::detail {

// `value` with up to `digits` significant digits ("%.*g").
inline std::string num(double value, int digits = 6) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

}  // namespace exofit::kinematics::detail
