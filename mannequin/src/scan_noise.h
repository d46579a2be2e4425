// SPDX-License-Identifier: GPL-3.0-or-later
// The scan simulator's random numbers and its depth-error model. Every draw is a pure function of
// (seed, stream, index), so a seed reproduces a scan bit for bit whatever the thread scheduling.
#pragma once

#include <cstdint>

#include "exofit/core/mesh.h"

namespace exofit::mannequin::detail {

// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit mixing function.
std::uint64_t splitMix64(std::uint64_t x);

// The key of draw `index` of `stream` under `seed`.
std::uint64_t drawKey(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

// Uniform in (0, 1] from the top 53 bits of `bits`.
double uniformOpen(std::uint64_t bits);

// A standard normal draw determined by `key` (Box–Muller).
double gaussian(std::uint64_t key);

// Streams of draws, one per use, so that changing one use leaves the others alone.
inline constexpr std::uint64_t kSampleNoiseStream = 1;
inline constexpr std::uint64_t kTransformStream = 2;
inline constexpr std::uint64_t kNoiseFieldStream = 3;

// A stationary Gaussian random field over space with standard deviation `sigmaMm` and Gaussian
// covariance σ²·exp(−r²/(2ℓ²)), ℓ = `correlationMm`, by random Fourier features (Rahimi & Recht
// 2007): f(x) = σ·√(2/M)·Σ cos(k_m·x + φ_m), k_m ~ N(0, I/ℓ²), φ_m ~ U[0, 2π).
class DepthErrorField {
 public:
  DepthErrorField(double sigmaMm, double correlationMm, std::uint64_t seed);

  // The field at `pointMm`, mm.
  double at(const Eigen::Vector3d& pointMm) const;

  // The field at every row of `pointsMm` (in parallel).
  Eigen::VectorXd atPoints(const Vertices& pointsMm) const;

 private:
  static constexpr int kFeatures = 128;
  double amplitude_ = 0.0;  // σ·√(2/M)
  Eigen::Matrix<double, kFeatures, 3> frequencies_;
  Eigen::Matrix<double, kFeatures, 1> phases_;
};

}  // namespace exofit::mannequin::detail
