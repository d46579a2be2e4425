// SPDX-License-Identifier: GPL-3.0-or-later
// The last steps of the reconstruction: what a scanner's software hands out is one or a few
// manifold surface pieces, not a soup with debris.
#pragma once

#include "exofit/core/mesh.h"

namespace exofit::mannequin::detail {

// What the repair changed.
struct ScanRepairReport {
  long long droppedDegenerateFaces = 0;  // faces with a repeated vertex or no area
  long long duplicatedVertices = 0;      // copies made to separate non-manifold edges and vertices
  long long debrisFaces = 0;             // faces of the pieces dropped as too small
  int pieces = 0;                        // pieces kept
  int filledHoles = 0;                   // pinholes closed
};

// `soup` (mm) made edge- and vertex-manifold by CGAL's orient_polygon_soup (which duplicates the
// vertices where more than two faces meet at an edge, or several fans at a vertex), with every
// connected piece whose area is below `minPieceAreaFraction` of the largest piece's dropped and
// unreferenced vertices removed, and every hole whose rim is shorter than
// `maxFilledPerimeterMm` triangulated and refined (CGAL's triangulate_and_refine_hole). Face
// orientation is kept.
Mesh repairScanMesh(const Mesh& soup, double minPieceAreaFraction, double maxFilledPerimeterMm,
                    ScanRepairReport& report);

}  // namespace exofit::mannequin::detail
