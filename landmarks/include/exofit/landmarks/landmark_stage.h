// SPDX-License-Identifier: GPL-3.0-or-later
// The landmark stage as one call, for pipelines (exofit design) and tools: a scan mesh in its own
// units and frame in, the landmark result (mm, the scan's frame) and the debug pictures out.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/core/units.h"
#include "exofit/landmarks/debug_images.h"
#include "exofit/landmarks/detect_landmarks.h"

namespace exofit::landmarks {

// What happens to the debug pictures.
enum class DebugPictures {
  None,      // not rendered
  InMemory,  // rendered into LandmarkStageOutput::pictures (PNG bytes)
  Files,     // rendered and written into LandmarkStageOptions::debugDir (also kept in memory)
};

struct LandmarkStageOptions {
  LandmarkOptions detection;       // side, P4 reading, given frame (givenFrame, mm), …
  std::optional<LengthUnit> unit;  // unit of the mesh's numbers; nullopt: from its size
  LandmarkOverrides overrides;     // hand-placed landmarks, scan frame, mm
  DebugPictures pictures = DebugPictures::None;  // whether and where the pictures go
  std::filesystem::path debugDir;                // for DebugPictures::Files (created if missing)
  BodyFrameMemo bodyFrame = {};  // the body frame kept between runs (detectLandmarks); empty: none
};

struct LandmarkStageOutput {
  LandmarkResult result;               // mm, in the scan's frame (its numbers × mm per unit)
  UnitInference unit;                  // the unit used and whether it was inferred
  LandmarkDiagnostics diagnostics;     // what the pictures show (working frame, 2D views)
  std::vector<DebugPicture> pictures;  // when pictures ≠ None
};

// Scales `scan` to mm (options.unit, or inferred), runs detectLandmarks and renders the debug
// pictures. On failure, with DebugPictures::Files, the pictures of the steps that ran are still
// written (they show why), and `failurePictures`, when given, receives them in memory.
// Errors: UnitsUndetermined (the size fits no unit; give the unit), TooFewElements (empty mesh),
// the errors of detectLandmarks (NotABody, LandmarkNotFound, SideMismatch), OutputWriteFailed.
Result<LandmarkStageOutput> runLandmarkStage(const Mesh& scan,
                                             const LandmarkStageOptions& options = {},
                                             const ProgressCallback& progress = {},
                                             std::vector<DebugPicture>* failurePictures = nullptr);

}  // namespace exofit::landmarks
