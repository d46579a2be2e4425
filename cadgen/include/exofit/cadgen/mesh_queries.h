// SPDX-License-Identifier: GPL-3.0-or-later
// Geometric queries on triangle meshes that the gate and the interference checks need, done with
// CGAL's exact predicates and AABB trees: wall and gap thickness by ray casting, self-
// intersections, and whether two placed solids overlap.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "exofit/core/mesh.h"
#include "exofit/core/transform.h"

namespace exofit::cadgen {

// Per-face thickness of a closed, outward-oriented mesh, mm. wallMm[f]: along the inward normal
// from the face's centroid to the first surface it meets (the material's thickness there);
// the normal is the surface's there: the area-weighted normal of f and of the faces sharing a
// vertex with it (those that turn less than 60° from f, unless f is a sliver of less than a
// tenth of the median face's area), so that a sliver's skewed normal does not send the ray out
// obliquely while sharp edges keep their faces' own normals; a face of a thousandth of the
// median face's area or less is not measured (+inf);
// gapMm[f]: along the outward normal to the first surface it meets (a slit or gap in the part).
// +inf where the ray meets nothing.
// confirmedWallMm[f]: f's wall confirmed by a neighbour: wallMm[f], or the thinnest wall among the
// faces sharing a vertex with f when all of them measure thicker (+inf when f is not
// measured). The gate's wall: a lone face at a crease, whose ray follows an ill-defined
// normal, is not a thin wall; a thin wall, or a notch along a line, is thin at a neighbour too.
struct ThicknessSamples {
  std::vector<double> wallMm = {};
  std::vector<double> gapMm = {};
  std::vector<double> confirmedWallMm = {};
};
ThicknessSamples measureThickness(const Mesh& mesh);

// confirmedWallMm from per-face walls (see ThicknessSamples): wallMm[f], or the thinnest wall of
// the faces sharing a vertex with f when every one of them is thicker. All +inf when wallMm
// does not have one value per face.
std::vector<double> wallsConfirmedByNeighbours(const Mesh& mesh, const std::vector<double>& wallMm);

// `mesh` with per-vertex colours showing its walls against `requiredMm` (> 0): each vertex
// takes the thinnest wall of its faces; red at half the requirement or less, through yellow, to
// green at the requirement and above. Where to look when the gate reports a thin wall.
Mesh wallMap(const Mesh& mesh, const ThicknessSamples& thickness, double requiredMm);

// Pairs of faces that intersect other than along a shared edge or vertex (CGAL PMP, exact
// predicates); nullopt when the faces do not form an edge-manifold, consistently oriented
// half-edge structure (the test is then not defined).
std::optional<long long> countSelfIntersections(const Mesh& mesh);

// A solid prepared for repeated overlap tests against other placed solids.
class CollisionMesh {
 public:
  explicit CollisionMesh(const Mesh& mesh);
  ~CollisionMesh();
  CollisionMesh(CollisionMesh&&) noexcept;
  CollisionMesh& operator=(CollisionMesh&&) noexcept;

  // True when the two solids share material: their surfaces intersect or one lies inside the
  // other. `thisFromOther` places `other`'s mesh in this mesh's frame.
  bool overlaps(const CollisionMesh& other, const Rigid3& thisFromOther) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exofit::cadgen
