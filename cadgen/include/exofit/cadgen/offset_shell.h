// SPDX-License-Identifier: GPL-3.0-or-later
// One-sided offset shells of the skin: the solid {g ≤ d ≤ g + w} ∩ region, where d is the
// signed distance to the closed skin, g the clearance left for padding and w the wall. Built
// from the distance field rather than by pushing vertices along normals, so concave skin never
// folds the shell onto itself ([PM18] §2: links are offsets of the scanned surface).
#pragma once

#include <Eigen/Geometry>

#include "exofit/cadgen/implicit_mesher.h"
#include "exofit/cadgen/sdf_primitives.h"
#include "exofit/cadgen/skin_surface.h"

namespace exofit::cadgen {

struct OffsetShellOptions {
  double clearanceMm = 2.0;          // g: skin to the shell's inner surface
  double thicknessMm = 3.0;          // w: the requested wall
  double borderRadiusMm = -1.0;      // rounding of the rim; < 0: w/2 (a full round)
  double meshingAllowanceMm = -1.0;  // added to w so the meshed wall measures ≥ w;
                                     // < 0: kMeshingAllowancePerVoxel × voxel
  double fieldSpacingMm = 1.0;       // lattice spacing of the cached skin distance
  MeshingOptions meshing = {};       // voxel size and repair
};

// The default meshing allowance, per mm of voxel: what a level-set mesh loses off a wall at its
// rims, ramps and cut edges (docs/cadgen.md, "Walls").
inline constexpr double kMeshingAllowancePerVoxel = 0.6;

// The wall actually modelled: w plus the meshing allowance, mm.
double modelledThicknessMm(const OffsetShellOptions& options);
// The same for a requested wall and voxel with the default allowance.
inline double modelledWallMm(double thicknessMm, double voxelMm) {
  return thicknessMm + kMeshingAllowancePerVoxel * voxelMm;
}
// The rim radius actually used, mm.
double borderRadiusMm(const OffsetShellOptions& options);

// Signed distance bound of the shell at a point with skin distance `d` and region value
// `region` (< 0 inside the region): a layer [inner, inner + thickness] intersected with the
// region, its rim rounded by `borderRadius`.
inline double shellValue(double d, double region, double innerMm, double thicknessMm,
                         double borderRadius) {
  return intersectRound(layerDistance(d, innerMm, thicknessMm), region, borderRadius);
}

// The same for a layer whose inner surface climbs with `slope` (mm of skin distance per mm
// along the skin): its skin-distance span is thickness·√(1 + slope²), so the wall measured
// normal to the climbing faces is still `thicknessMm`, and the value is divided by the same
// factor so it stays a distance bound (exact for a planar ramp).
inline double slopedShellValue(double d, double region, double innerMm, double slope,
                               double thicknessMm, double borderRadius) {
  const double stretch = std::sqrt(1.0 + slope * slope);
  const double layer =
      std::abs(d - innerMm - 0.5 * thicknessMm * stretch) / stretch - 0.5 * thicknessMm;
  return intersectRound(layer, region, borderRadius);
}

// The offset shell of `skin` over `region` (a signed distance, < 0 inside; an empty function
// means the whole skin), which lies inside `regionBoundsMm`. The region is evaluated at each
// point's footprint on the skin (SkinDistanceField::footprintMm), so it acts as an outline
// drawn on the skin. Errors: as meshImplicit.
Result<Mesh> offsetShell(const SkinSurface& skin, const DistanceFunction& region,
                         const Eigen::AlignedBox3d& regionBoundsMm,
                         const OffsetShellOptions& options = {}, MeshingReport* report = nullptr);

}  // namespace exofit::cadgen
