// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL's 3D Delaunay triangulation and fixed alpha shape behind a CGAL-free interface
// (internal to workspace; the one translation unit that includes the triangulation headers).
#pragma once

#include <memory>

#include "cell_complex.h"
#include "exofit/core/error.h"
#include "exofit/core/progress.h"

namespace exofit::workspace::detail {

// What CGAL's alpha shape classified at one alpha.
struct AlphaCells {
  double volumeMm3 = 0.0;  // sum over INTERIOR cells
  Eigen::Index interiorCells = 0;
  Faces regularFacets;  // REGULAR facets, oriented out of the interior, complex numbering
};

// A triangulation of a cloud, kept alive between the cell export and the alpha shape.
class Delaunay3 {
 public:
  enum class Purpose { CellsOnly, AlphaShape };

  enum class Insertion { Parallel, Sequential };

  // Triangulates `points` (Insertion::Parallel: CGAL's parallel insertion, where CGAL was
  // built with TBB). Errors: TooFewElements (fewer than 4 distinct points, or all on a plane).
  static Result<Delaunay3> build(const Vertices& points, Purpose purpose, Insertion insertion);

  Delaunay3(Delaunay3&&) noexcept;
  Delaunay3& operator=(Delaunay3&&) noexcept;
  ~Delaunay3();

  // The finite cells as flat arrays (vertex numbering fixed here, used by AlphaCells too).
  CellComplex cells() const;

  // CGAL Fixed_alpha_shape_3 at alpha = R² (CGAL's alpha is a squared radius). Consumes the
  // triangulation (it is swapped into the alpha shape); call once, after cells().
  // Requires Purpose::AlphaShape.
  AlphaCells alphaShape(double alphaRadiusMm);

 private:
  struct Impl;
  explicit Delaunay3(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace exofit::workspace::detail
