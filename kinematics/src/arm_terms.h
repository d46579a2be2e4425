// SPDX-License-Identifier: GPL-3.0-or-later
// The shared algebra of the closed forms (internal). Every variant places the same arm:
// with d3 = b1 + b2, [PM18] eqs. 6–8 read
//   A = c3·(d3 + m·c5) − m·s3·c4·s5     (the arm's reach along −z of the abduction frame)
//   B = s3·(d3 + m·c5) + m·c3·c4·s5     (its anterior reach)
//   C = m·s4·s5                          (its reach along the abduction frame's −x)
// and the shoulder joints rotate (A, B, C) into the base frame:
//   coronal:    P = (s12·A − c12·C + c1·cγ1 + x1,  B + h2 − c2 + y1,  −c12·A − s12·C + c1·sγ1 + z1)
//   transverse: u = s2·A − c2·C, w = −c2·A − s2·C, then P = Rz(γ1)·(u + c1, B + h2 − c2, ·)
//               + (x1, y1, w + z1) — the closed form of N_T (eq. 11), derived by expanding it.
#pragma once

#include <cmath>

#include "exofit/core/subject_parameters.h"

namespace exofit::kinematics::detail {

struct ArmTerms {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
};

inline ArmTerms armTerms(const ChainDimensions& d, double g3, double g4, double g5) {
  const double s3 = std::sin(g3), c3 = std::cos(g3);
  const double s4 = std::sin(g4), c4 = std::cos(g4);
  const double s5 = std::sin(g5), c5 = std::cos(g5);
  const double reach = d.b1Mm + d.b2Mm + d.mMm * c5;
  return {c3 * reach - d.mMm * s3 * c4 * s5, s3 * reach + d.mMm * c3 * c4 * s5, d.mMm * s4 * s5};
}

}  // namespace exofit::kinematics::detail
