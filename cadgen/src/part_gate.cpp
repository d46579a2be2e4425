// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/part_gate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "exofit/cadgen/mesh_queries.h"
#include "exofit/core/mesh_validation.h"

namespace exofit::cadgen {

namespace {

GateCheck passed(GateCriterion c, std::string detail, std::optional<double> measured = {},
                 std::optional<double> required = {}) {
  return {c, CheckOutcome::Passed, std::move(detail), measured, required};
}
GateCheck failed(GateCriterion c, std::string detail, std::optional<double> measured = {},
                 std::optional<double> required = {}) {
  return {c, CheckOutcome::Failed, std::move(detail), measured, required};
}
GateCheck skipped(GateCriterion c, std::string why) {
  return {c, CheckOutcome::Skipped, std::move(why), std::nullopt, std::nullopt};
}

std::string at(const Eigen::Vector3d& p) {
  return fmt::format("({:.1f}, {:.1f}, {:.1f}) mm", p.x(), p.y(), p.z());
}

Eigen::Vector3d centroid(const Mesh& m, std::size_t f) {
  const Eigen::Index i = static_cast<Eigen::Index>(f);
  return (Eigen::Vector3d(m.vertices.row(m.faces(i, 0))) +
          Eigen::Vector3d(m.vertices.row(m.faces(i, 1))) +
          Eigen::Vector3d(m.vertices.row(m.faces(i, 2)))) /
         3.0;
}

struct Thinnest {
  double value = std::numeric_limits<double>::infinity();
  std::size_t face = 0;
};
Thinnest thinnestOf(const std::vector<double>& values) {
  Thinnest t;
  for (std::size_t f = 0; f < values.size(); ++f)
    if (values[f] < t.value) t = {values[f], f};
  return t;
}

}  // namespace

GateReport gatePart(const Mesh& mesh, const GateOptions& options, ThicknessSamples* thickness) {
  GateReport r;
  const ValidationReport v = validateMesh(mesh);
  r.vertexCount = v.vertexCount;
  r.faceCount = v.faceCount;
  r.boundaryEdges = v.boundaryEdges;
  r.nonManifoldEdges = v.nonManifoldEdges;
  r.nonManifoldVertices = v.nonManifoldVertices;
  r.inconsistentEdges = v.inconsistentEdges;
  r.components = v.components;
  r.areaMm2 = v.surfaceAreaMm2;
  r.boundsMm = boundingBox(mesh.vertices);
  using C = GateCriterion;
  if (v.faceCount == 0 || v.nonFiniteVertices > 0 || v.outOfRangeFaces > 0) {
    const std::string why =
        v.faceCount == 0 ? "the mesh has no faces"
                         : fmt::format("{} non-finite vertices and {} faces with invalid indices",
                                       v.nonFiniteVertices, v.outOfRangeFaces);
    for (GateCriterion c : kAllGateCriteria)
      r.checks.push_back(c == C::Closed ? failed(c, why) : skipped(c, "the mesh is unreadable"));
    return r;
  }

  const bool closed = v.boundaryEdges == 0;
  if (closed)
    r.checks.push_back(passed(C::Closed, "no boundary edge", 0.0, 0.0));
  else {
    const double longest = v.boundaryLoops.empty() ? 0.0 : v.boundaryLoops.front().lengthMm;
    r.checks.push_back(failed(
        C::Closed,
        fmt::format("{} boundary edges in {} holes (longest rim {:.1f} mm): the surface is open; "
                    "close the holes in the modelling tool",
                    v.boundaryEdges, v.boundaryLoops.size(), longest),
        double(v.boundaryEdges), 0.0));
  }

  const bool manifold = v.nonManifoldEdges == 0 && v.nonManifoldVertices == 0;
  if (manifold)
    r.checks.push_back(passed(C::EdgeManifold, "every edge has two faces, every vertex one fan"));
  else
    r.checks.push_back(failed(C::EdgeManifold,
                              fmt::format("{} edges with three or more faces and {} pinched "
                                          "vertices: the solid is not a 2-manifold",
                                          v.nonManifoldEdges, v.nonManifoldVertices),
                              double(v.nonManifoldEdges + v.nonManifoldVertices), 0.0));

  const bool oriented = v.inconsistentEdges == 0;
  if (oriented)
    r.checks.push_back(passed(C::ConsistentOrientation, "neighbouring faces agree"));
  else
    r.checks.push_back(failed(C::ConsistentOrientation,
                              fmt::format("{} edges where neighbouring faces disagree: flipped "
                                          "faces; recompute normals in the modelling tool",
                                          v.inconsistentEdges),
                              double(v.inconsistentEdges), 0.0));

  std::optional<long long> crossings;
  if (v.nonManifoldEdges == 0 && oriented) crossings = countSelfIntersections(mesh);
  if (!crossings)
    r.checks.push_back(
        skipped(C::NoSelfIntersections,
                "not evaluated: needs an edge-manifold, consistently oriented mesh"));
  else {
    r.selfIntersectingPairs = *crossings;
    if (*crossings == 0)
      r.checks.push_back(passed(C::NoSelfIntersections, "no two faces cross", 0.0, 0.0));
    else
      r.checks.push_back(failed(C::NoSelfIntersections,
                                fmt::format("{} pairs of faces cross each other: the surface "
                                            "intersects itself",
                                            *crossings),
                                double(*crossings), 0.0));
  }

  if (v.components == 1)
    r.checks.push_back(passed(C::SingleComponent, "one connected solid", 1.0, 1.0));
  else
    r.checks.push_back(
        failed(C::SingleComponent,
               fmt::format("{} separate pieces: a part must be one solid", v.components),
               double(v.components), 1.0));

  const bool solid = closed && manifold && oriented && crossings && *crossings == 0;
  if (!closed || !oriented || v.nonManifoldEdges > 0)
    r.checks.push_back(skipped(C::PositiveVolume, "not evaluated: needs a closed, oriented mesh"));
  else {
    const double volume = signedVolume(mesh);
    r.volumeMm3 = volume;
    if (volume > 0.0)
      r.checks.push_back(
          passed(C::PositiveVolume, fmt::format("{:.3f} cm³", volume / 1000.0), volume, 0.0));
    else
      r.checks.push_back(
          failed(C::PositiveVolume,
                 fmt::format("signed volume {:.3f} cm³: the faces point inward", volume / 1000.0),
                 volume, 0.0));
  }

  if (!solid || !r.volumeMm3 || *r.volumeMm3 <= 0.0) {
    r.checks.push_back(skipped(C::MinimumWall, "not evaluated: needs a valid closed solid"));
    r.checks.push_back(skipped(C::PrinterResolution, "not evaluated: needs a valid closed solid"));
    return r;
  }
  ThicknessSamples t = measureThickness(mesh);
  // The requested wall is judged on walls confirmed by a neighbouring face (see
  // ThicknessSamples::confirmedWallMm); the printer's resolution below, face by face.
  const Thinnest wall = thinnestOf(t.confirmedWallMm);
  const Thinnest face = thinnestOf(t.wallMm);
  const Thinnest gap = thinnestOf(t.gapMm);
  if (std::isfinite(wall.value)) r.minWallMm = wall.value;
  const std::string single = face.value < wall.value - 0.005
                                 ? fmt::format("; thinnest single face {:.2f} mm", face.value)
                                 : std::string();
  if (options.minWallMm <= 0.0)
    r.checks.push_back(passed(C::MinimumWall,
                              fmt::format("no wall requested; thinnest wall {:.2f} mm at {}{}",
                                          wall.value, at(centroid(mesh, wall.face)), single),
                              wall.value, 0.0));
  else if (wall.value >= options.minWallMm)
    r.checks.push_back(passed(
        C::MinimumWall,
        fmt::format("thinnest wall {:.2f} mm ≥ {:.2f} mm{}", wall.value, options.minWallMm, single),
        wall.value, options.minWallMm));
  else {
    long long below = 0;
    for (double w : t.confirmedWallMm) below += w < options.minWallMm;
    r.checks.push_back(
        failed(C::MinimumWall,
               fmt::format("thinnest wall {:.2f} mm < {:.2f} mm requested, at {} ({} faces below): "
                           "thicken the part there",
                           wall.value, options.minWallMm, at(centroid(mesh, wall.face)), below),
               wall.value, options.minWallMm));
  }

  const double res = options.printerResolutionMm;
  const double thinnest = std::min(face.value, gap.value);
  r.thinnestMm = thinnest;
  for (std::size_t f = 0; f < t.wallMm.size(); ++f)
    r.thinFaces += t.wallMm[f] < res || t.gapMm[f] < res;
  if (thinnest >= res)
    r.checks.push_back(
        passed(C::PrinterResolution,
               fmt::format("thinnest wall {:.2f} mm, narrowest gap {} ≥ {:.2f} mm", face.value,
                           std::isfinite(gap.value) ? fmt::format("{:.2f} mm", gap.value)
                                                    : std::string("none"),
                           res),
               thinnest, res));
  else {
    const bool isWall = face.value <= gap.value;
    const Thinnest& where = isWall ? face : gap;
    r.checks.push_back(failed(
        C::PrinterResolution,
        fmt::format("{} of {:.2f} mm at {} is below the printer resolution {:.2f} mm ({} faces): "
                    "{}",
                    isWall ? "a wall" : "a gap", where.value, at(centroid(mesh, where.face)), res,
                    r.thinFaces, isWall ? "it would not print" : "it would fuse shut"),
        thinnest, res));
  }
  if (thickness) *thickness = std::move(t);
  return r;
}

std::string gateText(const GateReport& report) {
  std::string out;
  for (const GateCheck& c : report.checks)
    out += fmt::format("  {:<24} {:<8} {}\n", gateCriterionName(c.criterion),
                       checkOutcomeName(c.outcome), c.detail);
  return out;
}

}  // namespace exofit::cadgen
