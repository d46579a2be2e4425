// SPDX-License-Identifier: GPL-3.0-or-later
// Repair of generated solids: what a level-set mesher can emit (duplicate or degenerate faces,
// non-manifold vertices, folded faces that self-intersect, inward orientation) is fixed here,
// and what cannot be fixed is reported, never hidden.
#pragma once

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit::cadgen {

struct RepairOptions {
  int smoothingRounds = 6;  // local relaxation rounds tried on folded, then self-intersecting faces
  bool allowRemoveAndRefill = true;  // then CGAL's remove-and-refill of what remains
};

// What the repair found and did.
struct RepairReport {
  long long facesIn = 0, facesOut = 0;
  long long degenerateOrDuplicateRemoved = 0;  // soup clean-up (CGAL repair_polygon_soup)
  long long nonManifoldVerticesSplit = 0;
  long long selfIntersectionsFound = 0;  // intersecting face pairs before repair
  long long selfIntersectionsLeft = 0;   // after repair (0 when repaired)
  int smoothingRoundsUsed = 0;
  long long foldedFacesFound = 0;  // turned > 60° from their neighbourhood, relaxed first
  long long foldedFacesLeft = 0;
  bool removedAndRefilled = false;
  bool reoriented = false;               // faces flipped to point outward
  long long smallComponentsRemoved = 0;  // components of < 1 % of the largest's faces
};

// Cleans a closed triangle soup into a closed, outward, self-intersection-free mesh.
// Errors: TooFewElements (nothing left), ProcessingFailed (the soup cannot be oriented into a
// manifold or self-intersections remain; the message says how many and where).
Result<Mesh> repairSolid(const Mesh& mesh, const RepairOptions& options = {},
                         RepairReport* report = nullptr);

}  // namespace exofit::cadgen
