// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/sliding_ring.h"

#include <cmath>
#include <limits>

namespace exofit::cadgen {

namespace {

using Vec = Eigen::Vector3d;

// Signed distance of the annulus ρ ∈ [r0, r1], ζ ∈ [z0, z1] about the axis (exact, 2-D box in
// the (ρ, ζ) half-plane), its four edges rounded with radius `round` (0: sharp).
double annulus(double rho, double zeta, double r0, double r1, double z0, double z1,
               double round = 0.0) {
  const double radial = std::abs(rho - 0.5 * (r0 + r1)) - 0.5 * (r1 - r0);
  const double axial = std::abs(zeta - 0.5 * (z0 + z1)) - 0.5 * (z1 - z0);
  return round > 0.0 ? intersectRound(radial, axial, round) : combine2d(radial, axial);
}

}  // namespace

double innerRingOuterRadiusMm(const SlidingRingDesign& d) {
  return d.innerRadiusMm + d.innerThicknessMm;
}
double outerRingInnerRadiusMm(const SlidingRingDesign& d) {
  return innerRingOuterRadiusMm(d) + d.runningClearanceMm;
}
double outerRingOuterRadiusMm(const SlidingRingDesign& d) {
  return outerRingInnerRadiusMm(d) + d.ribHeightMm + d.outerThicknessMm;
}
double innerRingWidthMm(const SlidingRingDesign& d) {
  return d.outerWidthMm + 2.0 * (d.runningClearanceMm + d.lugLengthMm);
}

DistanceFunction ringPieceDistance(const SlidingRingDesign& d, RingPiece piece) {
  const bool outer = piece == RingPiece::OuterA || piece == RingPiece::OuterB;
  const double side = (piece == RingPiece::OuterA || piece == RingPiece::InnerA) ? 1.0 : -1.0;
  const Vec n = (d.splitNormal - d.splitNormal.dot(d.axis) * d.axis).normalized();
  const Vec cut = d.axis.cross(n);  // the split plane holds the axis and this direction
  const double rInner = d.innerRadiusMm, rRun = innerRingOuterRadiusMm(d);
  const double rOuter0 = outerRingInnerRadiusMm(d), rOuter1 = outerRingOuterRadiusMm(d);
  const double halfOuter = 0.5 * d.outerWidthMm, halfInner = 0.5 * innerRingWidthMm(d);
  const double c = d.runningClearanceMm;
  // Sharp convex edges mesh as chamfers whose normals lean toward one face, and the gate's
  // inward ray from such a face leaves through the other one within a fraction of a voxel
  // (0.22 mm measured at the split of the inner ring, 1 mm voxel): the convex edges are rounded.
  const double e = std::max(d.edgeRadiusMm, 0.0);
  return [=](const Vec& p) {
    const Vec v = p - d.centreMm;
    const double zeta = v.dot(d.axis);
    const Vec radial = v - zeta * d.axis;
    const double rho = radial.norm();
    const double across = v.dot(n);  // signed distance from the split plane
    double body;
    if (outer) {
      // Outer ring with the groove the rib runs in.
      body = annulus(rho, zeta, rOuter0, rOuter1, -halfOuter, halfOuter, e);
      const double groove = annulus(rho, zeta, rOuter0 - 1.0, rOuter0 + d.ribHeightMm + c,
                                    -0.5 * d.ribWidthMm - c, 0.5 * d.ribWidthMm + c);
      body = subtractRound(body, groove, e);
    } else {
      // Inner ring, wider than the outer one, with the rib on its running face.
      body = annulus(rho, zeta, rInner, rRun, -halfInner, halfInner, e);
      const double rib = annulus(rho, zeta, rRun - 1.0, rRun + d.ribHeightMm, -0.5 * d.ribWidthMm,
                                 0.5 * d.ribWidthMm, e);
      body = unite(body, rib);
    }
    // Lugs at both cut lines (±cut), one per half: outward of the outer ring within its width;
    // on the inner ring's axial extensions, where the outer ring does not reach.
    double lugs = std::numeric_limits<double>::infinity();
    const double r0 = outer ? rOuter1 - 1.0 : rRun - 1.0;
    const double r1 = (outer ? rOuter1 : rRun) + d.lugLengthMm;
    const double holeAt = 0.5 * ((outer ? rOuter1 : rRun) + r1);
    const double thick =
        std::abs(side * across - 0.5 * (d.splitGapMm + d.lugThicknessMm)) - 0.5 * d.lugThicknessMm;
    const double zLug = 0.5 * (halfOuter + c + halfInner);
    const double axial = outer
                             ? std::abs(zeta) - halfOuter
                             : std::abs(std::abs(zeta) - zLug) - 0.5 * (halfInner - halfOuter - c);
    for (double at : {-1.0, 1.0}) {
      const double along = at * v.dot(cut);
      const double radialBox = std::abs(along - 0.5 * (r0 + r1)) - 0.5 * (r1 - r0);
      double lug = intersectRound(intersectRound(radialBox, thick, e), axial, e);
      for (double z : {outer ? 0.0 : -zLug, outer ? 0.0 : zLug}) {
        const Vec centre = d.centreMm + at * holeAt * cut + z * d.axis;
        lug = subtractRound(lug,
                            cappedCylinderDistance(p, centre, n, 0.5 * d.boltHoleMm,
                                                   -d.lugThicknessMm - d.splitGapMm - 1.0,
                                                   d.lugThicknessMm + d.splitGapMm + 1.0),
                            e);
      }
      lugs = std::min(lugs, lug);
    }
    const double half = 0.5 * d.splitGapMm - side * across;  // ≤ 0 on this piece's side
    return intersectRound(uniteRound(body, lugs, 1.0), half, e);
  };
}

Eigen::AlignedBox3d ringBounds(const SlidingRingDesign& d) {
  const double r = outerRingOuterRadiusMm(d) + d.lugLengthMm + 2.0;
  const double h = 0.5 * innerRingWidthMm(d) + 2.0;
  Eigen::AlignedBox3d box;
  const Vec u = d.axis.unitOrthogonal(), w = d.axis.cross(u);
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0})
      for (double c : {-1.0, 1.0}) box.extend(d.centreMm + a * r * u + b * r * w + c * h * d.axis);
  return box;
}

}  // namespace exofit::cadgen
