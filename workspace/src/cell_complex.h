// SPDX-License-Identifier: GPL-3.0-or-later
// A Delaunay tetrahedralisation as flat arrays (internal to workspace): what the paper's
// radius filter, the automatic R and the boundary extraction work on, free of CGAL types.
#pragma once

#include <array>
#include <vector>

#include "exofit/core/mesh.h"
#include "exofit/workspace/concave_hull.h"

namespace exofit::workspace::detail {

// Finite cells of a 3D triangulation. Neighbour −1 is the outside (an infinite cell).
struct CellComplex {
  Vertices points;                             // #V×3, mm (Delaunay vertices)
  std::vector<std::array<int, 4>> vertices;    // per cell: vertex indices
  std::vector<std::array<int, 4>> neighbours;  // per cell: cell opposite vertex i, or −1
  std::vector<double> squaredRadius;           // per cell: circumradius², mm²
  std::vector<double> volume;                  // per cell: mm³
};

// One evaluation of the filter r ≤ R.
struct Filtered {
  double volumeMm3 = 0.0;
  Eigen::Index keptCells = 0;
  std::vector<std::array<int, 2>> boundary;  // (cell, i): face opposite vertex i of a kept cell
};

// Kept cells at radius R (r² ≤ R²) and the faces between kept and not kept.
Filtered filterCells(const CellComplex& complex, double radiusMm);

// The boundary faces as triangles, each oriented away from its kept cell.
Faces orientedFaces(const CellComplex& complex, const std::vector<std::array<int, 2>>& boundary);

// Vertices of the complex in no cell with r² ≤ R².
Eigen::Index verticesOutside(const CellComplex& complex, double radiusMm);

// Sum of all cell volumes (the convex hull), mm³.
double totalVolume(const CellComplex& complex);

}  // namespace exofit::workspace::detail
