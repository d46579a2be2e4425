// SPDX-License-Identifier: GPL-3.0-or-later
// The scissors mechanism's printable parts and the interference check on the meshes themselves:
// the parts are posed rigidly about the centre and tested for shared material across θ2, so
// the first contacts of what will be printed, not of an idealised model, are compared with
// [C19] eq. 24 and θ2min = 2nβ.
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "exofit/cadgen/implicit_mesher.h"
#include "exofit/cadgen/scissors_mechanism.h"
#include "exofit/core/transform.h"

namespace exofit::cadgen {

// One meshed part of the mechanism, in the mechanism frame at the pose it was built at.
struct ScissorsPart {
  int linkIndex = 0;      // into ScissorsLayout::links
  std::string name = {};  // e.g. "ssm_link_P0_B1"
  std::string role = {};  // "scissors_link", "scissors_base_mount", "scissors_end_mount"
  Mesh mesh = {};
  std::vector<BoreRecord> bores = {};  // mechanism frame
};

// Meshes every link and mount at `pose`. Errors: as meshImplicit, naming the part.
Result<std::vector<ScissorsPart>> buildScissorsParts(const ScissorsLayout& layout,
                                                     const ScissorsPose& pose,
                                                     const MeshingOptions& meshing = {
                                                         .voxelMm = 0.3});

// First contacts of the meshed parts across θ2, folding and stretching from `pose` (the pose
// the parts were built at): a 1° scan, then bisection to `toleranceRad`.
ScissorsReport meshContacts(const ScissorsLayout& layout, const std::vector<ScissorsPart>& parts,
                            const ScissorsPose& pose,
                            double toleranceRad = 0.02 * std::numbers::pi / 180);

}  // namespace exofit::cadgen
