// SPDX-License-Identifier: GPL-3.0-or-later
// The fit check: how far a skin-fitted part's inner surface lies from the skin, over its area,
// against the clearance it was built for; and a coloured gap map to see where it does not fit.
#pragma once

#include <functional>

#include "exofit/cadgen/skin_surface.h"
#include "exofit/core/part_report.h"

namespace exofit::cadgen {

struct FitOptions {
  double toleranceMm = 0.3;        // accepted |gap − target|
  double requiredFraction = 0.95;  // share of the inner area that must be within tolerance
  double facingCos = 0.8;          // a face is inner when its normal points at the skin within
                                   // acos(0.8) ≈ 37° and it lies nearer than target + w/2
};

// The intended gap at a point on the inner surface (constant g for shells; a ramp on links
// that climb from one layer to the next), mm; NaN where the surface is not skin-fitted (a
// boss, a ring's bore, the wall of a cut), which the fit check then leaves out.
using GapTarget = std::function<double(const Eigen::Vector3d& pointMm)>;

// Fit statistics of `part` against `skin`: area-weighted mean, p5, p95, min, max of the gap
// over the inner surface, and the share within tolerance. `thicknessMm` separates the inner
// from the outer surface.
// `known`, a field on `skin` (the part's own), spares the exact skin query of a face that is
// certainly not inner: one where the target is NaN, or whose distance the field's known nodes
// bound above target + w/2. The statistics are the same with it or without.
FitStatistics measureFit(const Mesh& part, const SkinSurface& skin, const GapTarget& target,
                         double thicknessMm, const FitOptions& options = {},
                         const SkinDistanceField* known = nullptr);

// The part with per-vertex colours: on the inner surface blue where the gap is too small, green
// within tolerance, red where too large; grey elsewhere (write it as PLY).
Mesh gapMap(const Mesh& part, const SkinSurface& skin, const GapTarget& target, double thicknessMm,
            const FitOptions& options = {}, const SkinDistanceField* known = nullptr);

}  // namespace exofit::cadgen
