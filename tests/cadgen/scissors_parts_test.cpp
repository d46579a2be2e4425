// SPDX-License-Identifier: GPL-3.0-or-later
// The scissors links as printed: the first contacts of the meshes across θ2 fall within 1° of
// θ2min = 2nβ and θ2max = 2n·θ2′ ([C19] eq. 24).
#include <gtest/gtest.h>

#include <numbers>
#include <string>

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

PartSet buildParts(const Params& p) {
  ScissorsDesign d;
  d.alphaRad = p.alpha * kDeg;
  d.betaRad = p.beta * kDeg;
  d.rhombi = p.n;
  d.innerRadiusMm = p.radiusMm;
  const double mid = 0.5 * (theta2MinFormulaRad(d) + theta2MaxFormulaRad(d));
  Result<PartSet> set = generateScissorsParts(d, {0.0, mid, 0.0}, {.voxelMm = 0.4});
  EXPECT_TRUE(set) << set.error().message;
  return set ? std::move(*set) : PartSet{};
}

class ScissorsParts : public ::testing::TestWithParam<Params> {};

// The interference check on the meshes that will be printed, and what the mesher and repair
// guarantee for every link: a closed, oriented, self-intersection-free single solid (the wall
// and feature-size criteria: the next test).
TEST_P(ScissorsParts, FirstContactsOnTheMeshesMatchTheFormulas) {
  const PartSet set = buildParts(GetParam());
  ASSERT_GE(set.parts.size(), 4u);
  for (const GeneratedPart& part : set.parts) {
    for (const GateCheck& c : part.record.gate.checks)
      if (c.criterion != GateCriterion::MinimumWall &&
          c.criterion != GateCriterion::PrinterResolution) {
        EXPECT_EQ(c.outcome, CheckOutcome::Passed)
            << part.record.name << " " << gateCriterionName(c.criterion) << ": " << c.detail;
      }
    EXPECT_FALSE(part.record.bores.empty()) << part.record.name;
  }
  ASSERT_TRUE(set.manifest.scissors);
  const ScissorsReport& r = *set.manifest.scissors;
  ASSERT_TRUE(r.theta2MinContactDeg && r.theta2MaxContactDeg)
      << "no contact found: " << r.minContactPair << " / " << r.maxContactPair;
  EXPECT_NEAR(*r.theta2MinContactDeg, r.theta2MinFormulaDeg, 1.0) << r.minContactPair;
  EXPECT_NEAR(*r.theta2MaxContactDeg, r.theta2MaxFormulaDeg, 1.0) << r.maxContactPair;
}

// Every link passes the whole gate, walls of at least the requested 2 mm included. The
// bearing's seat leaves a floor of that wall in its layer; with a 1 mm floor (the 623 bearing,
// 4 mm wide in a 5 mm layer) every link with a housing measured 1.01 mm.
TEST_P(ScissorsParts, EveryLinkPassesTheGate) {
  const PartSet set = buildParts(GetParam());
  for (const GeneratedPart& part : set.parts)
    EXPECT_TRUE(part.record.gate.passed()) << part.record.name << "\n"
                                           << gateText(part.record.gate);
  EXPECT_TRUE(set.manifest.failures.empty());
}

// The [C19] prototype and designs with other n, α, β.
INSTANTIATE_TEST_SUITE_P(SeveralDesigns, ScissorsParts,
                         ::testing::Values(Params{35, 8, 2, 60}, Params{28, 6, 3, 90},
                                           Params{40, 10, 1, 80}),
                         [](const ::testing::TestParamInfo<Params>& i) {
                           return "alpha" + std::to_string(int(i.param.alpha)) + "_beta" +
                                  std::to_string(int(i.param.beta)) + "_n" +
                                  std::to_string(i.param.n);
                         });

}  // namespace
}  // namespace exofit::cadgen
