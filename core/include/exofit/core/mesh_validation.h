// SPDX-License-Identifier: GPL-3.0-or-later
// The door check of every mesh: what is wrong with it, counted and located, as a report.
#pragma once

#include <optional>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit {

// One closed chain of boundary edges (a hole or an open rim).
struct BoundaryLoop {
  int edgeCount = 0;
  double lengthMm = 0.0;
};

// Everything validateMesh found. Counts are of elements, not of occurrences.
struct ValidationReport {
  Eigen::Index vertexCount = 0;
  Eigen::Index faceCount = 0;
  Eigen::Index nonFiniteVertices = 0;       // vertices with a NaN or infinite coordinate
  Eigen::Index outOfRangeFaces = 0;         // faces with an index < 0 or ≥ #V
  Eigen::Index degenerateFaces = 0;         // repeated index or zero area
  Eigen::Index duplicateFaces = 0;          // faces whose vertex set repeats an earlier face
  Eigen::Index unreferencedVertices = 0;    // vertices no face uses
  Eigen::Index edgeCount = 0;               // distinct undirected edges
  Eigen::Index boundaryEdges = 0;           // edges with one face
  Eigen::Index nonManifoldEdges = 0;        // edges with three or more faces
  Eigen::Index nonManifoldVertices = 0;     // vertices whose faces form two or more fans
  Eigen::Index inconsistentEdges = 0;       // two-face edges traversed the same way by both faces
  std::vector<BoundaryLoop> boundaryLoops;  // longest first
  int components = 0;                       // face sets connected through shared vertices
  int eulerCharacteristic = 0;              // V − E + F over referenced vertices
  bool orientationConsistent = true;
  bool closed = false;  // no boundary and no non-manifold edge
  double surfaceAreaMm2 = 0.0;
  std::optional<double> volumeMm3;  // set when closed and consistently oriented
};

// Validates topology and geometry of `mesh`. Never fails: faces with out-of-range indices are
// counted and skipped for the other checks.
ValidationReport validateMesh(const Mesh& mesh);

// What makes a mesh unusable as input: non-finite coordinates, out-of-range indices, fewer than
// 4 vertices or 2 faces, or (when `requireManifold`) non-manifold edges. nullopt when usable.
std::optional<Error> fatalDefect(const ValidationReport& report, bool requireManifold = true);

}  // namespace exofit
