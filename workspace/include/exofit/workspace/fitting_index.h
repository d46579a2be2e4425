// SPDX-License-Identifier: GPL-3.0-or-later
// The anatomic fitting index ([PM18] eq. 1) of a device workspace M against a user's R:
//   P(k) = (1 − k)·|R ∩ M| / |R| + k·|R ∩ M| / |M|,  k ∈ [0, 1],
// and the pipeline that gets the three volumes from two clouds. Volumes mm³.
#pragma once

#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/workspace/concave_hull.h"
#include "exofit/workspace/intersection.h"

namespace exofit::workspace {

// The three volumes of eq. 1.
struct FittingIndex {
  double humanMm3 = 0.0;         // |R|
  double deviceMm3 = 0.0;        // |M|
  double intersectionMm3 = 0.0;  // |R ∩ M|

  double p0() const { return intersectionMm3 / humanMm3; }           // share of R the device covers
  double p1() const { return intersectionMm3 / deviceMm3; }          // share of M the user can use
  double at(double k) const { return (1.0 - k) * p0() + k * p1(); }  // [PM18] eq. 1
};

// Checks the volumes: positive |R| and |M|, 0 ≤ |R ∩ M| ≤ min(|R|, |M|)·(1 + tolerance).
// Errors: InvalidArgument.
Result<FittingIndex> makeFittingIndex(double humanMm3, double deviceMm3, double intersectionMm3,
                                      double relativeTolerance = 1e-6);

// Which surface stands for a workspace in the intersection.
enum class SolidSurface {
  HullWhenValid,  // the hull's boundary when checkSolid accepts it, else its alpha wrap
  AlwaysWrap,     // always the alpha wrap (volumes grow by about area × offset)
};

struct FitOptions {
  HullOptions hull = {};  // for both clouds (method, R or automatic)
  SolidSurface solid = SolidSurface::HullWhenValid;
  WrapOptions wrap = {};       // when a hull is wrapped
  ColumnOptions columns = {};  // the independent estimate of |R ∩ M|
};

// A workspace ready to be intersected.
struct WorkspaceSolid {
  Hull hull;   // concave hull of the cloud
  Mesh solid;  // the closed surface used for intersections
  bool wrapped = false;
  double volumeMm3() const { return wrapped ? signedVolume(solid) : hull.volumeMm3; }
};

// The hull of `points` and the solid that stands for it. Errors: as computeConcaveHull and
// wrapSolid.
Result<WorkspaceSolid> prepareWorkspace(const Vertices& points, const FitOptions& options);

// One device against one user.
struct WorkspaceFit {
  FittingIndex index;                  // from the exact intersection
  double columnIntersectionMm3 = 0.0;  // the independent estimate
  double columnSpacingMm = 0.0;        // its column spacing
  Mesh intersection;                   // surface of R ∩ M
};

// Exact |R ∩ M| (corefinement) checked by columns. Errors: as intersectSolids,
// InvalidArgument (volumes out of range).
Result<WorkspaceFit> fitWorkspaces(const WorkspaceSolid& human, const WorkspaceSolid& device,
                                   const FitOptions& options);

}  // namespace exofit::workspace
