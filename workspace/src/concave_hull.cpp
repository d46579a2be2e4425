// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/concave_hull.h"

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "cell_complex.h"
#include "delaunay.h"

namespace exofit::workspace {

namespace {

using detail::CellComplex;
using detail::Delaunay3;

Status checkPoints(const Vertices& points) {
  if (points.rows() < 4)
    return fail(ErrorCode::TooFewElements,
                fmt::format("{} points; a volume needs at least 4", points.rows()));
  if (!points.allFinite())
    return fail(ErrorCode::NonFiniteValue, "the cloud has NaN or infinite coordinates");
  return {};
}

void report(const ProgressCallback& progress, std::string_view stage, double fraction) {
  if (progress) progress(stage, fraction);
}

HullTopology topologyAt(const CellComplex& c, double radiusMm, detail::Filtered* keep = nullptr) {
  detail::Filtered f = detail::filterCells(c, radiusMm);
  const HullTopology t = analyzeSurface(detail::orientedFaces(c, f.boundary));
  if (keep) *keep = std::move(f);
  return t;
}

struct Search {
  double radiusMm = 0.0;
  double lowMm = 0.0;
  int evaluations = 0;
};

// [PM18] §5: "the minimum value of R that will avoid the occurrence of holes on the surface",
// read as: the boundary is closed, manifold and in one piece. The criterion is not monotone
// in R for every cloud; the search returns an R that passes with a failing R below it within
// the tolerance (the smallest such R when the criterion switches once).
Result<Search> searchRadius(const CellComplex& c, const AutoRadiusOptions& o,
                            const ProgressCallback& progress) {
  Search s;
  auto acceptable = [&](double r) -> Result<bool> {
    if (++s.evaluations > o.maxEvaluations)
      return fail(ErrorCode::NumericalFailure,
                  fmt::format("the automatic R search made {} evaluations without converging; "
                              "give R explicitly",
                              o.maxEvaluations));
    report(progress, "radius", std::min(0.95, s.evaluations / 20.0));
    return topologyAt(c, r).acceptable();
  };
  const double maxRadius =
      std::sqrt(*std::max_element(c.squaredRadius.begin(), c.squaredRadius.end()));
  const double minRadius =
      std::sqrt(*std::min_element(c.squaredRadius.begin(), c.squaredRadius.end()));
  const Eigen::AlignedBox3d box = boundingBox(c.points);
  double lo = 0.0, hi = std::min(maxRadius, box.diagonal().norm() / 4.0);
  Result<bool> ok = acceptable(hi);
  if (!ok) return std::unexpected(ok.error());
  if (*ok) {
    lo = hi / 2.0;
    while (true) {
      if (lo < minRadius) break;  // keeps no cell: fails by definition
      ok = acceptable(lo);
      if (!ok) return std::unexpected(ok.error());
      if (!*ok) break;
      hi = lo;
      lo /= 2.0;
    }
    lo = std::max(lo, minRadius * (1.0 - 1e-12));
  } else {
    while (true) {
      lo = hi;
      if (hi >= maxRadius)
        return fail(ErrorCode::NumericalFailure,
                    "even the convex hull fails the closed/manifold/one-piece test; the cloud "
                    "may be degenerate");
      hi = std::min(2.0 * hi, maxRadius);
      ok = acceptable(hi);
      if (!ok) return std::unexpected(ok.error());
      if (*ok) break;
    }
  }
  while (hi / lo - 1.0 > o.relativeTolerance) {
    const double mid = std::sqrt(lo * hi);
    ok = acceptable(mid);
    if (!ok) return std::unexpected(ok.error());
    (*ok ? hi : lo) = mid;
  }
  s.radiusMm = hi;
  s.lowMm = lo;
  report(progress, "radius", 1.0);
  return s;
}

// Faces rotated to start at their smallest index and sorted, so the surface does not depend
// on the triangulation's cell order (which parallel insertion varies).
Mesh canonicalSurface(const Vertices& points, Faces faces) {
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    Eigen::Index k = 0;
    faces.row(f).minCoeff(&k);
    const Eigen::RowVector3i r = faces.row(f);
    faces.row(f) << r((k + 0) % 3), r((k + 1) % 3), r((k + 2) % 3);
  }
  std::vector<Eigen::Index> order(static_cast<size_t>(faces.rows()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::lexicographical_compare(faces.row(a).data(), faces.row(a).data() + 3,
                                        faces.row(b).data(), faces.row(b).data() + 3);
  });
  Mesh m;
  m.vertices = points;
  m.faces.resize(faces.rows(), 3);
  for (size_t i = 0; i < order.size(); ++i)
    m.faces.row(static_cast<Eigen::Index>(i)) = faces.row(order[i]);
  return removeUnreferencedVertices(m);
}

}  // namespace

std::string_view hullMethodName(HullMethod method) {
  return method == HullMethod::Paper ? "paper" : "alpha";
}

std::optional<HullMethod> parseHullMethod(std::string_view text) {
  if (text == "paper") return HullMethod::Paper;
  if (text == "alpha") return HullMethod::AlphaShape;
  return std::nullopt;
}

namespace {

Delaunay3::Insertion insertionFor(int threads) {
  return threads == 1 ? Delaunay3::Insertion::Sequential : Delaunay3::Insertion::Parallel;
}

// Runs `work` on `threads` TBB workers (0: all cores).
template <class Work>
auto withThreads(int threads, const Work& work) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  return arena.execute(work);
}

Result<Hull> concaveHull(const Vertices& points, const HullOptions& o) {
  if (o.alphaRadiusMm && !(std::isfinite(*o.alphaRadiusMm) && *o.alphaRadiusMm > 0.0))
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("the hull radius R must be a positive length in mm, got {}", *o.alphaRadiusMm));
  report(o.progress, "delaunay", 0.0);
  // The paper's filter needs only the exported cells, so its triangulation is freed at once;
  // the alpha shape keeps its triangulation until the classification.
  std::optional<Delaunay3> alphaDt;
  CellComplex complex;
  {
    Result<Delaunay3> dt =
        Delaunay3::build(points,
                         o.method == HullMethod::AlphaShape ? Delaunay3::Purpose::AlphaShape
                                                            : Delaunay3::Purpose::CellsOnly,
                         insertionFor(o.threads));
    if (!dt) return std::unexpected(dt.error());
    complex = dt->cells();
    if (o.method == HullMethod::AlphaShape) alphaDt.emplace(std::move(*dt));
  }
  report(o.progress, "delaunay", 1.0);

  Hull hull;
  hull.method = o.method;
  hull.inputPoints = points.rows();
  hull.distinctPoints = complex.points.rows();
  hull.cells = static_cast<Eigen::Index>(complex.vertices.size());
  hull.convexHullVolumeMm3 = detail::totalVolume(complex);
  if (o.alphaRadiusMm) {
    hull.alphaRadiusMm = *o.alphaRadiusMm;
  } else {
    Result<Search> s = searchRadius(complex, o.autoRadius, o.progress);
    if (!s) return std::unexpected(s.error());
    hull.alphaRadiusMm = s->radiusMm;
    hull.radiusAutomatic = true;
    hull.radiusBracketLowMm = s->lowMm;
    hull.radiusEvaluations = s->evaluations;
  }

  Faces faces;
  if (o.method == HullMethod::Paper) {
    const detail::Filtered f = detail::filterCells(complex, hull.alphaRadiusMm);
    hull.volumeMm3 = f.volumeMm3;
    hull.keptCells = f.keptCells;
    faces = detail::orientedFaces(complex, f.boundary);
  } else {
    report(o.progress, "alpha shape", 0.0);
    const detail::AlphaCells a = alphaDt->alphaShape(hull.alphaRadiusMm);
    alphaDt.reset();
    hull.volumeMm3 = a.volumeMm3;
    hull.keptCells = a.interiorCells;
    faces = a.regularFacets;
    report(o.progress, "alpha shape", 1.0);
  }
  hull.topology = analyzeSurface(faces);
  hull.pointsOutside = detail::verticesOutside(complex, hull.alphaRadiusMm);
  if (hull.keptCells == 0) {
    const double smallest =
        std::sqrt(*std::min_element(complex.squaredRadius.begin(), complex.squaredRadius.end()));
    hull.warnings.push_back(
        fmt::format("R = {:.4g} mm keeps no tetrahedron (the smallest circumradius is {:.4g} mm)",
                    hull.alphaRadiusMm, smallest));
  } else if (!hull.topology.acceptable()) {
    hull.warnings.push_back(fmt::format(
        "at R = {:.4g} mm the boundary is {} ({} pieces, {} non-manifold edges, {} "
        "non-manifold vertices); a larger R closes it",
        hull.alphaRadiusMm, hull.topology.manifold() ? "manifold but split" : "not manifold",
        hull.topology.components, hull.topology.nonManifoldEdges,
        hull.topology.nonManifoldVertices));
  }
  if (o.surface == HullSurface::Build) {
    report(o.progress, "surface", 0.0);
    hull.surface = canonicalSurface(complex.points, std::move(faces));
    report(o.progress, "surface", 1.0);
  }
  return hull;
}

}  // namespace

Result<Hull> computeConcaveHull(const Vertices& points, const HullOptions& o) {
  if (Status s = checkPoints(points); !s) return std::unexpected(s.error());
  if (o.threads < 0)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("threads must be 0 (all cores) or more, got {}", o.threads));
  return withThreads(o.threads, [&] { return concaveHull(points, o); });
}

Result<std::vector<RadiusSample>> sweepHullRadius(const Vertices& points,
                                                  const std::vector<double>& radiiMm,
                                                  const ProgressCallback& progress, int threads) {
  if (Status s = checkPoints(points); !s) return std::unexpected(s.error());
  if (threads < 0) return fail(ErrorCode::InvalidArgument, "threads must be 0 or more");
  for (double r : radiiMm)
    if (!(std::isfinite(r) && r > 0.0))
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("hull radii must be positive lengths in mm, got {}", r));
  CellComplex complex;
  {
    Result<Delaunay3> dt = withThreads(threads, [&] {
      return Delaunay3::build(points, Delaunay3::Purpose::CellsOnly, insertionFor(threads));
    });
    if (!dt) return std::unexpected(dt.error());
    complex = dt->cells();
  }
  std::vector<RadiusSample> out;
  for (size_t i = 0; i < radiiMm.size(); ++i) {
    detail::Filtered f;
    RadiusSample s;
    s.alphaRadiusMm = radiiMm[i];
    s.topology = withThreads(threads, [&] { return topologyAt(complex, radiiMm[i], &f); });
    s.volumeMm3 = f.volumeMm3;
    s.keptCells = f.keptCells;
    out.push_back(s);
    report(progress, "radius sweep", static_cast<double>(i + 1) / radiiMm.size());
  }
  return out;
}

}  // namespace exofit::workspace
