// SPDX-License-Identifier: GPL-3.0-or-later
// The A3 circular sliding radial joint ([PM18] §2, spec §6.1): an inner cuff ring of inner
// radius t + clearance turning inside an outer ring about the humeral axis A3. A rib on the
// inner ring runs in a groove of the outer ring (it guides the rotation and holds the rings
// axially) with a running clearance all round; both rings are split in two along a plane
// through A3 so they can be put on around the arm, and bolted together at lugs.
#pragma once

#include <Eigen/Geometry>

#include "exofit/cadgen/sdf_primitives.h"

namespace exofit::cadgen {

struct SlidingRingDesign {
  Eigen::Vector3d centreMm = Eigen::Vector3d::Zero();      // on A3, at b1 from the GH centre
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         // A3, unit
  Eigen::Vector3d splitNormal = Eigen::Vector3d::UnitX();  // ⟂ axis: piece A lies on its + side
  double innerRadiusMm = 50.0;      // t + clearance: the bore of the inner ring
  double innerThicknessMm = 4.0;    // radial wall of the inner ring
  double outerThicknessMm = 5.0;    // radial wall of the outer ring outside the groove
  double runningClearanceMm = 0.3;  // radial and axial play between the rings
  double outerWidthMm = 16.0;       // axial width of the outer ring
  double lugLengthMm = 9.0;         // how far a lug stands out, and the inner ring's extension
  double lugThicknessMm = 5.0;      // each half's lug, along splitNormal
  double ribHeightMm = 2.0;         // the guiding rib's radial height
  double ribWidthMm = 5.0;          // … and axial width
  double splitGapMm = 0.8;          // kerf between the two halves
  double boltHoleMm = 3.4;          // M3 clearance through the lugs
  double edgeRadiusMm = 1.0;        // rounding of the convex edges (ring faces, split, lugs)
};

enum class RingPiece {
  OuterA,  // outer ring half on the + side of the split (joined to the upper-arm link)
  OuterB,  // its clamp half
  InnerA,  // inner cuff ring half on the + side (joined to the cuff link)
  InnerB,  // its clamp half
};

// Radii derived from the design, mm.
double innerRingOuterRadiusMm(const SlidingRingDesign& d);  // inner ring's running face
double outerRingInnerRadiusMm(const SlidingRingDesign& d);  // outer ring's running face
double outerRingOuterRadiusMm(const SlidingRingDesign& d);
double innerRingWidthMm(const SlidingRingDesign& d);  // axial, with the lug extensions

// Signed distance of one piece, mm.
DistanceFunction ringPieceDistance(const SlidingRingDesign& design, RingPiece piece);

// Bounding box of the whole joint (both rings and lugs), mm.
Eigen::AlignedBox3d ringBounds(const SlidingRingDesign& design);

}  // namespace exofit::cadgen
