// SPDX-License-Identifier: GPL-3.0-or-later
// The volume of a point cloud as a concave hull ([PM18] §5): the Delaunay tetrahedra whose
// circumsphere radius is at most R form the solid, its boundary is the set of faces no two
// kept tetrahedra share. Two computations: the paper's filter and CGAL's fixed alpha shape
// (alpha = R², the same cells by definition, classified with exact predicates). Lengths mm.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"

namespace exofit::workspace {

enum class HullMethod {
  Paper,       // [PM18]: circumradius of each Delaunay cell ≤ R, computed here in double
  AlphaShape,  // CGAL Fixed_alpha_shape_3 at alpha = R² (interior cells, regular facets)
};

std::string_view hullMethodName(HullMethod method);                // "paper" / "alpha"
std::optional<HullMethod> parseHullMethod(std::string_view text);  // inverse

// Shape of the boundary surface of the kept cells.
struct HullTopology {
  Eigen::Index faces = 0;                // boundary triangles
  Eigen::Index vertices = 0;             // vertices on the boundary
  Eigen::Index edges = 0;                // distinct boundary edges
  Eigen::Index openEdges = 0;            // edges with one face (never for a cell complex)
  Eigen::Index nonManifoldEdges = 0;     // edges with four or more faces
  Eigen::Index nonManifoldVertices = 0;  // vertices whose faces form several fans
  int components = 0;                    // face sets connected through edges
  int eulerCharacteristic = 0;           // V − E + F (2 for a sphere)

  bool closed() const { return faces > 0 && openEdges == 0; }
  bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0; }
  // The paper's criterion for "no holes": closed, manifold, one piece.
  bool acceptable() const { return closed() && manifold() && components == 1; }
};

// How the automatic R is searched: the smallest R whose boundary is acceptable(), by
// doubling/halving from the cloud's diagonal to a bracket, then geometric bisection.
struct AutoRadiusOptions {
  double relativeTolerance = 0.005;  // stop when hi/lo − 1 is below this
  int maxEvaluations = 60;           // give up (NumericalFailure) after this many
};

enum class HullSurface {
  Build,  // return the boundary surface as a mesh
  Skip,   // volume only (saves time and memory)
};

struct HullOptions {
  HullMethod method = HullMethod::Paper;
  std::optional<double> alphaRadiusMm =
      std::nullopt;                   // R in mm; nullopt: automatic (see AutoRadiusOptions)
  AutoRadiusOptions autoRadius = {};  // used when alphaRadiusMm is nullopt
  HullSurface surface = HullSurface::Build;
  int threads = 0;  // worker threads: 0 all cores (parallel Delaunay insertion), 1 sequential
  ProgressCallback progress = {};  // stages "delaunay", "radius", "alpha shape", "surface"
};

// The hull and how it was obtained.
struct Hull {
  HullMethod method = HullMethod::Paper;
  double volumeMm3 = 0.0;             // volume of the kept cells, mm³
  double alphaRadiusMm = 0.0;         // R used, mm
  bool radiusAutomatic = false;       // R came from the search
  double radiusBracketLowMm = 0.0;    // automatic R: largest R tried that failed the criterion
  int radiusEvaluations = 0;          // automatic R: boundary evaluations made
  double convexHullVolumeMm3 = 0.0;   // all finite Delaunay cells (R = ∞), mm³
  Eigen::Index inputPoints = 0;       // points given
  Eigen::Index distinctPoints = 0;    // Delaunay vertices (duplicates merged)
  Eigen::Index pointsOutside = 0;     // vertices in no kept cell (left out of the hull)
  Eigen::Index cells = 0;             // finite Delaunay tetrahedra
  Eigen::Index keptCells = 0;         // tetrahedra kept
  HullTopology topology;              // of the boundary at R
  Mesh surface;                       // boundary, outward, mm (empty with HullSurface::Skip)
  std::vector<std::string> warnings;  // e.g. R below every circumradius
};

// The concave hull of `points` (#P×3, mm). Errors: TooFewElements (fewer than 4 distinct
// points, or all on one plane), NonFiniteValue, InvalidArgument (R not positive),
// NumericalFailure (the automatic search found no acceptable R).
Result<Hull> computeConcaveHull(const Vertices& points, const HullOptions& options = {});

// Volume and boundary shape at one R, from a single triangulation for many R.
struct RadiusSample {
  double alphaRadiusMm = 0.0;
  double volumeMm3 = 0.0;
  Eigen::Index keptCells = 0;
  HullTopology topology;
};

// The paper's hull at each of `radiiMm` (any order), one Delaunay triangulation for all.
// Errors: as computeConcaveHull.
Result<std::vector<RadiusSample>> sweepHullRadius(const Vertices& points,
                                                  const std::vector<double>& radiiMm,
                                                  const ProgressCallback& progress = {},
                                                  int threads = 0);

// Topology of a triangle soup's surface as HullTopology counts it (exposed for tests).
HullTopology analyzeSurface(const Faces& faces);

}  // namespace exofit::workspace
