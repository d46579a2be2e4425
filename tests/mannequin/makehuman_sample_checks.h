// SPDX-License-Identifier: GPL-3.0-or-later
// The posed samples (../shared/data/makehuman-hm08-posed-samples) rebuilt from their own inputs
// and compared with their vertices, faces, joints, skin points, angles and applied targets.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "exofit/mannequin/makehuman_subject.h"

namespace exofit::test {

// The options a sample's JSON describes (macros, extra targets, the requested left-arm pose, or
// the rest pose when `posed` is false).
mannequin::MakeHumanSubjectOptions optionsOfSample(const nlohmann::json& doc, bool posed);

// Builds the sample `name` (its NAME.json) and expects our mesh to equal `plyName`.ply and our
// truth its ground_truth_posed (or _rest_pose) to 0.01 mm; prints the largest errors.
void expectReproducesSample(const mannequin::MakeHumanAssets& assets, const std::string& name,
                            const std::string& plyName, bool posed);

}  // namespace exofit::test
