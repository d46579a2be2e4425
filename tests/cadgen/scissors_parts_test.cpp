// SPDX-License-Identifier: GPL-3.0-or-later
// The scissors links as printed: every link and mount passes the gate, and the first contacts
// of the meshes across θ2 fall within 1° of θ2min = 2nβ and θ2max = 2n·θ2′ ([C19] eq. 24).
#include <gtest/gtest.h>

#include <numbers>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/part_gate.h"

namespace exofit::cadgen {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Params {
  double alpha, beta;
  int n;
  double radiusMm;
};

class ScissorsParts : public ::testing::TestWithParam<Params> {};

TEST_P(ScissorsParts, GatedAndFirstContactsOnTheMeshesMatchTheFormulas) {
  const Params p = GetParam();
  ScissorsDesign d;
  d.alphaRad = p.alpha * kDeg;
  d.betaRad = p.beta * kDeg;
  d.rhombi = p.n;
  d.innerRadiusMm = p.radiusMm;
  const double mid = 0.5 * (theta2MinFormulaRad(d) + theta2MaxFormulaRad(d));
  const Result<PartSet> set = generateScissorsParts(d, {0.0, mid, 0.0}, {.voxelMm = 0.4});
  ASSERT_TRUE(set) << set.error().message;
  // 4 layers: links on 1 and 2, the mounts on 0 and 3; 4n links (each rhombus side; crossing
  // links pivoted at their middle) and two mounts.
  EXPECT_GE(set->parts.size(), 4u);
  for (const GeneratedPart& part : set->parts) {
    EXPECT_TRUE(part.record.gate.passed()) << part.record.name << "\n"
                                           << gateText(part.record.gate);
    EXPECT_FALSE(part.record.bores.empty()) << part.record.name;
  }
  EXPECT_TRUE(set->manifest.failures.empty()) << set->manifest.failures.front();
  ASSERT_TRUE(set->manifest.scissors);
  const ScissorsReport& r = *set->manifest.scissors;
  ASSERT_TRUE(r.theta2MinContactDeg && r.theta2MaxContactDeg)
      << "no contact found: " << r.minContactPair << " / " << r.maxContactPair;
  EXPECT_NEAR(*r.theta2MinContactDeg, r.theta2MinFormulaDeg, 1.0) << r.minContactPair;
  EXPECT_NEAR(*r.theta2MaxContactDeg, r.theta2MaxFormulaDeg, 1.0) << r.maxContactPair;
}

// The [C19] prototype and designs with other n, α, β.
INSTANTIATE_TEST_SUITE_P(SeveralDesigns, ScissorsParts,
                         ::testing::Values(Params{35, 8, 2, 60}, Params{28, 6, 3, 90},
                                           Params{40, 10, 1, 80}));

}  // namespace
}  // namespace exofit::cadgen
