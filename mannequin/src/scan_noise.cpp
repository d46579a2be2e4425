// SPDX-License-Identifier: GPL-3.0-or-later
#include "scan_noise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>

namespace exofit::mannequin::detail {

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t drawKey(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return splitMix64(splitMix64(splitMix64(seed) ^ stream) ^ index);
}

double uniformOpen(std::uint64_t bits) { return double((bits >> 11) + 1) * 0x1.0p-53; }

double gaussian(std::uint64_t key) {
  const double u1 = uniformOpen(splitMix64(key));
  const double u2 = uniformOpen(splitMix64(key ^ 0xD1B54A32D192ED03ull));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

DepthErrorField::DepthErrorField(double sigmaMm, double correlationMm, std::uint64_t seed) {
  amplitude_ = sigmaMm * std::sqrt(2.0 / kFeatures);
  for (int m = 0; m < kFeatures; ++m) {
    for (int k = 0; k < 3; ++k)
      frequencies_(m, k) =
          gaussian(drawKey(seed, kNoiseFieldStream, std::uint64_t(4 * m + k))) / correlationMm;
    phases_(m) = 2.0 * std::numbers::pi *
                 uniformOpen(drawKey(seed, kNoiseFieldStream, std::uint64_t(4 * m + 3)));
  }
}

double DepthErrorField::at(const Eigen::Vector3d& pointMm) const {
  return amplitude_ * ((frequencies_ * pointMm + phases_).array().cos().sum());
}

Eigen::VectorXd DepthErrorField::atPoints(const Vertices& pointsMm) const {
  Eigen::VectorXd values(pointsMm.rows());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, pointsMm.rows(), 1024),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
                      for (Eigen::Index i = range.begin(); i != range.end(); ++i)
                        values[i] = at(pointsMm.row(i).transpose());
                    });
  return values;
}

}  // namespace exofit::mannequin::detail
