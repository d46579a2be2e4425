// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/low_discrepancy.h"

#include <gtest/gtest.h>

#include <set>

namespace exofit::workspace {
namespace {

// Points 9–12 of the unscrambled Joe–Kuo sequence in 8 dimensions, as scipy.stats.qmc.Sobol
// (which uses the same direction numbers) gives them.
TEST(LowDiscrepancy, SobolMatchesTheJoeKuoSequence) {
  const Eigen::MatrixXd p = quasiRandomPoints(QuasiRandomSequence::Sobol, 12, 8);
  Eigen::Matrix<double, 4, 8> want;
  want << 0.1875, 0.3125, 0.9375, 0.4375, 0.5625, 0.3125, 0.4375, 0.9375,  //
      0.6875, 0.8125, 0.4375, 0.9375, 0.0625, 0.8125, 0.9375, 0.4375,      //
      0.9375, 0.0625, 0.6875, 0.1875, 0.3125, 0.5625, 0.1875, 0.1875,      //
      0.4375, 0.5625, 0.1875, 0.6875, 0.8125, 0.0625, 0.6875, 0.6875;
  EXPECT_EQ(p.bottomRows(4), want);
  EXPECT_EQ(p.row(0), Eigen::RowVectorXd::Zero(8));
  EXPECT_EQ(p.row(2).head(2), Eigen::RowVector2d(0.75, 0.25));
}

// A (t, s)-sequence in base 2: the first 2^k points put one point in each of the 2^k
// intervals of every coordinate; every 2-D projection of 4096 points fills at least a quarter
// of a 64 × 64 grid (t ≤ 2 for that resolution).
TEST(LowDiscrepancy, SobolStratifiesEveryCoordinate) {
  const int k = 12;
  const long n = 1L << k;
  const Eigen::MatrixXd p =
      quasiRandomPoints(QuasiRandomSequence::Sobol, n, kMaxQuasiRandomDimensions);
  for (int d = 0; d < p.cols(); ++d) {
    std::set<long> cells;
    for (long i = 0; i < n; ++i) cells.insert(static_cast<long>(p(i, d) * n));
    EXPECT_EQ(static_cast<long>(cells.size()), n) << "dimension " << d;
  }
  for (int a = 0; a < p.cols(); ++a)
    for (int b = a + 1; b < p.cols(); ++b) {
      std::set<long> cells;
      for (long i = 0; i < n; ++i)
        cells.insert(static_cast<long>(p(i, a) * 64) * 64 + static_cast<long>(p(i, b) * 64));
      EXPECT_GE(static_cast<long>(cells.size()), 1024) << a << "," << b;
    }
}

TEST(LowDiscrepancy, HaltonIsTheRadicalInverse) {
  const Eigen::MatrixXd p = quasiRandomPoints(QuasiRandomSequence::Halton, 3, 2);
  EXPECT_DOUBLE_EQ(p(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(p(1, 0), 0.25);
  EXPECT_DOUBLE_EQ(p(2, 0), 0.75);
  EXPECT_DOUBLE_EQ(p(0, 1), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(p(1, 1), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(p(2, 1), 1.0 / 9.0);
  EXPECT_EQ(parseSequence("sobol"), QuasiRandomSequence::Sobol);
  EXPECT_FALSE(parseSequence("random"));
}

}  // namespace
}  // namespace exofit::workspace
