// SPDX-License-Identifier: GPL-3.0-or-later
// A closed, smooth stand-in for a scanned subject (upper torso, neck, right arm abducted 35°,
// elbow flexed 90°) built from blended capsules and meshed by cadgen, with its axes and joints
// known by construction: the fixture cadgen's part tests run on until the mannequin's samples
// exist. Body frame: x right, y anterior, z up, mm.
#pragma once

#include <vector>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/core/mesh.h"

namespace exofit::test {

struct SyntheticSubject {
  Mesh skin;                     // closed, outward
  cadgen::PartLayout layout;     // axes, joints, t, ring position in the mesh frame
};

// A ball beside the body, not joined to it: another body part in the scan (the chest, for a
// forearm flexed toward it) that a part meant for a limb must leave alone.
struct LooseBall {
  Eigen::Vector3d centreMm;
  double radiusMm = 0.0;
};

// Meshed at `voxelMm` (3 mm: ~80 k faces), with `balls` in the scan beside the body.
SyntheticSubject syntheticSubject(double voxelMm = 3.0, const std::vector<LooseBall>& balls = {});

}  // namespace exofit::test
