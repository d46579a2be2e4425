// SPDX-License-Identifier: GPL-3.0-or-later
// Quasi-random point sets in the unit cube for joint-space sweeps: Sobol (Joe–Kuo direction
// numbers, Gray-code order) and Halton (radical inverses in the first primes).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace exofit::workspace {

enum class QuasiRandomSequence { Sobol, Halton };

std::string_view sequenceName(QuasiRandomSequence sequence);              // "sobol" / "halton"
std::optional<QuasiRandomSequence> parseSequence(std::string_view text);  // inverse

// The largest dimension supported (the direction-number table and the prime list).
inline constexpr int kMaxQuasiRandomDimensions = 8;

// `count` points of the sequence in [0, 1)^dimensions, row i = point i (Sobol starts at 0,
// Halton at index 1). Assertion: 1 ≤ dimensions ≤ kMaxQuasiRandomDimensions.
Eigen::MatrixXd quasiRandomPoints(QuasiRandomSequence sequence, long count, int dimensions);

}  // namespace exofit::workspace
