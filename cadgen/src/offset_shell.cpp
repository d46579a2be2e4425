// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/offset_shell.h"

namespace exofit::cadgen {

double modelledThicknessMm(const OffsetShellOptions& o) {
  const double allowance =
      o.meshingAllowanceMm >= 0.0 ? o.meshingAllowanceMm
                                  : kMeshingAllowancePerVoxel * o.meshing.voxelMm;
  return o.thicknessMm + allowance;
}

double borderRadiusMm(const OffsetShellOptions& o) {
  return o.borderRadiusMm >= 0.0 ? o.borderRadiusMm : 0.5 * modelledThicknessMm(o);
}

Result<Mesh> offsetShell(const SkinSurface& skin, const DistanceFunction& region,
                         const Eigen::AlignedBox3d& regionBoundsMm, const OffsetShellOptions& o,
                         MeshingReport* report) {
  const double w = modelledThicknessMm(o);
  const double r = borderRadiusMm(o);
  const double reach = o.clearanceMm + w + 2.0 * o.meshing.voxelMm;
  Eigen::AlignedBox3d skinBox = boundingBox(skin.mesh().vertices);
  skinBox.min().array() -= reach;
  skinBox.max().array() += reach;
  Eigen::AlignedBox3d bounds = region ? regionBoundsMm.intersection(skinBox) : skinBox;
  if (bounds.isEmpty())
    return fail(ErrorCode::InvalidArgument, "the shell's region does not meet the skin");
  const auto field = std::make_shared<SkinDistanceField>(
      skin, samplingBox(bounds, o.meshing.voxelMm), o.fieldSpacingMm);
  const double g = o.clearanceMm;
  ImplicitSolid solid{.signedDistanceMm =
                          [field, region, g, w, r](const Eigen::Vector3d& p) {
                            const double d = field->signedDistanceMm(p);
                            if (!region) return layerDistance(d, g, w);
                            const Eigen::Vector3d foot = field->smoothFootprintMm(p, d);
                            return shellValue(d, region(foot), g, w, r);
                          },
                      .boundsMm = bounds,
                      // The footprint moves faster than the point over concave skin (by ρ/(ρ −
                      // d)); 1.5 covers curvature radii down to 3 d.
                      .lipschitz = 1.5};
  return meshImplicit(solid, o.meshing, report);
}

}  // namespace exofit::cadgen
