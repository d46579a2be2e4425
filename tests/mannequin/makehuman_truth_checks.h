// SPDX-License-Identifier: GPL-3.0-or-later
// Checks every MakeHuman subject's truth must pass, whatever its parameters (test helper).
#pragma once

#include "exofit/mannequin/makehuman_subject.h"

namespace exofit::test {

// The truth agrees with itself and with docs/makehuman.md's conventions: frame, P1 depth and
// direction, P5/P6 around GH, axes through their joints and orthogonal where defined, d1–d4 and
// t consistent with the joints, the requested pose reached, a closed outward body mesh.
void expectConsistentTruth(const mannequin::MakeHumanSubject& s,
                           const mannequin::MakeHumanSubjectOptions& o);

}  // namespace exofit::test
