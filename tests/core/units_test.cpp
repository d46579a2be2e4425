// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/units.h"

#include <gtest/gtest.h>

namespace exofit {
namespace {

Vertices bodyBox(double heightMm, double scaleToFile) {
  Vertices v(2, 3);
  v << 0, 0, 0, 0.4 * heightMm, 0.3 * heightMm, heightMm;
  return v / scaleToFile;
}

TEST(InferUnits, BodySizedExtentsPickTheirUnit) {
  for (double height : {400.0, 900.0, 1750.0, 2400.0}) {
    EXPECT_EQ(inferUnits(bodyBox(height, 1.0))->unit, LengthUnit::Millimetre) << height;
    EXPECT_EQ(inferUnits(bodyBox(height, 10.0))->unit, LengthUnit::Centimetre) << height;
    EXPECT_EQ(inferUnits(bodyBox(height, 100.0))->unit, LengthUnit::Decimetre) << height;
    EXPECT_EQ(inferUnits(bodyBox(height, 1000.0))->unit, LengthUnit::Metre) << height;
  }
}

TEST(InferUnits, ExtentThatFitsNoBodyIsRefusedWithAHint) {
  const auto r = inferUnits(bodyBox(5.0, 1000.0));  // 5 µm in metres... or 5 mm of something
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::UnitsUndetermined);
  EXPECT_NE(r.error().message.find("--units"), std::string::npos);
  EXPECT_EQ(inferUnits(bodyBox(2800.0, 1.0)).error().code, ErrorCode::UnitsUndetermined);
}

TEST(InferUnits, CandidateRangesAreDisjoint) {
  // The body range spans less than a factor of 10, so no extent fits two units.
  EXPECT_LT(kBodyExtentMaxMm / kBodyExtentMinMm, 10.0);
}

TEST(InferUnits, EmptyAndNonFiniteInputs) {
  EXPECT_EQ(inferUnits(Vertices(0, 3)).error().code, ErrorCode::TooFewElements);
  Vertices v = bodyBox(1000, 1);
  v(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(inferUnits(v).error().code, ErrorCode::NonFiniteValue);
}

TEST(Units, NamesRoundTrip) {
  for (LengthUnit u :
       {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Decimetre, LengthUnit::Metre})
    EXPECT_EQ(parseUnit(unitName(u)), u);
  EXPECT_EQ(parseUnit("MM"), LengthUnit::Millimetre);
  EXPECT_FALSE(parseUnit("inch").has_value());
  Vertices v = bodyBox(1, 1);
  scaleToMillimetres(v, LengthUnit::Metre);
  EXPECT_DOUBLE_EQ(v(1, 2), 1000.0);
}

}  // namespace
}  // namespace exofit
