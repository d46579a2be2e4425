// SPDX-License-Identifier: GPL-3.0-or-later
// Intersection volume |R ∩ M| of two workspace solids ([PM18] Table 7), two independent ways:
// exact corefinement of closed meshes (CGAL Polygon Mesh Processing) and an estimate that
// integrates the overlap of both solids along vertical columns (no CGAL). Lengths mm.
#pragma once

#include <optional>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit::workspace {

// Whether a surface bounds a solid that corefinement accepts.
struct SolidCheck {
  bool closed = false;            // no boundary edge
  bool manifold = false;          // no non-manifold edge or vertex
  bool selfIntersecting = false;  // faces that cross (checked only when closed and manifold)
  bool outward = false;           // positive enclosed volume
  double volumeMm3 = 0.0;         // enclosed volume when closed
  bool usable() const { return closed && manifold && !selfIntersecting && outward; }
  std::string problem() const;  // "", or what is wrong in words
};

// Checks a surface for corefinement.
SolidCheck checkSolid(const Mesh& surface);

// The exact intersection of two solids.
struct SolidIntersection {
  double volumeMm3 = 0.0;  // |A ∩ B|, mm³ (0 when disjoint)
  Mesh surface;            // the intersection's boundary (empty when disjoint)
};

// |A ∩ B| by corefinement of two closed, manifold, self-intersection-free, outward meshes
// (e.g. hull surfaces that passed the automatic R, or wrapSolid outputs; never a raw
// alpha-shape boundary, which can be non-manifold). Errors: NonManifoldInput (a mesh is not
// such a solid; the message says which and suggests wrapSolid), ProcessingFailed.
Result<SolidIntersection> intersectSolids(const Mesh& a, const Mesh& b);

struct WrapOptions {
  double alphaMm = 0.0;   // size of the wrapping ball; 0: 1/100 of the bounding-box diagonal
  double offsetMm = 0.0;  // distance of the wrap from the input; 0: alphaMm / 30
};

// A watertight, 2-manifold, self-intersection-free surface enclosing `surface` at offsetMm
// (CGAL alpha_wrap_3); its volume exceeds the input's by about area × offset.
// Errors: TooFewElements (empty input), ProcessingFailed.
Result<Mesh> wrapSolid(const Mesh& surface, const WrapOptions& options = {});

struct ColumnOptions {
  long columns = 1L << 19;  // vertical sample lines over the footprint (spacing from this)
};

// A volume integrated over vertical columns: along each line the crossings with the surface
// give exact inside intervals (winding number), the columns sample x and y (midpoint rule,
// offset off the grid so lines miss vertices).
struct ColumnEstimate {
  double volumeMm3 = 0.0;
  long nx = 0, ny = 0;     // columns along x and y
  double spacingMm = 0.0;  // distance between columns
};

// Volume of one closed outward mesh by columns. Errors: TooFewElements (no faces).
Result<ColumnEstimate> columnVolume(const Mesh& surface, const ColumnOptions& options = {});

// |A ∩ B| by columns: per line, the length inside both. Errors: TooFewElements (no faces).
Result<ColumnEstimate> columnIntersectionVolume(const Mesh& a, const Mesh& b,
                                                const ColumnOptions& options = {});

}  // namespace exofit::workspace
