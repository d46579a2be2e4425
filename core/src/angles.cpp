// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/angles.h"

#include <cmath>

namespace exofit {

double wrapAngle(double angleRad) {
  double a = std::remainder(angleRad, 2.0 * kPi);  // [−π, π]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace exofit
