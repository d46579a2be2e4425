// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/fitting_index.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace exofit::workspace {

Result<FittingIndex> makeFittingIndex(double human, double device, double intersection,
                                      double tolerance) {
  if (!(std::isfinite(human) && human > 0.0) || !(std::isfinite(device) && device > 0.0))
    return fail(ErrorCode::InvalidArgument,
                fmt::format("workspace volumes must be positive (user {} mm³, device {} mm³)",
                            human, device));
  if (!(std::isfinite(intersection) && intersection >= 0.0 &&
        intersection <= std::min(human, device) * (1.0 + tolerance)))
    return fail(ErrorCode::InvalidArgument,
                fmt::format("the intersection {} mm³ must lie between 0 and the smaller volume "
                            "({} mm³)",
                            intersection, std::min(human, device)));
  return FittingIndex{human, device, std::min(intersection, std::min(human, device))};
}

Result<WorkspaceSolid> prepareWorkspace(const Vertices& points, const FitOptions& o) {
  HullOptions hullOptions = o.hull;
  hullOptions.surface = HullSurface::Build;
  Result<Hull> hull = computeConcaveHull(points, hullOptions);
  if (!hull) return std::unexpected(hull.error());
  WorkspaceSolid w;
  w.hull = std::move(*hull);
  if (o.solid == SolidSurface::HullWhenValid && checkSolid(w.hull.surface).usable()) {
    w.solid = w.hull.surface;
    return w;
  }
  Result<Mesh> wrap = wrapSolid(w.hull.surface, o.wrap);
  if (!wrap) return std::unexpected(wrap.error());
  w.solid = std::move(*wrap);
  w.wrapped = true;
  return w;
}

Result<WorkspaceFit> fitWorkspaces(const WorkspaceSolid& human, const WorkspaceSolid& device,
                                   const FitOptions& o) {
  Result<SolidIntersection> exact = intersectSolids(human.solid, device.solid);
  if (!exact) return std::unexpected(exact.error());
  Result<ColumnEstimate> columns = columnIntersectionVolume(human.solid, device.solid, o.columns);
  if (!columns) return std::unexpected(columns.error());
  Result<FittingIndex> index =
      makeFittingIndex(human.volumeMm3(), device.volumeMm3(), exact->volumeMm3, 1e-3);
  if (!index) return std::unexpected(index.error());
  WorkspaceFit fit;
  fit.index = *index;
  fit.columnIntersectionMm3 = columns->volumeMm3;
  fit.columnSpacingMm = columns->spacingMm;
  fit.intersection = std::move(exact->surface);
  return fit;
}

}  // namespace exofit::workspace
