// SPDX-License-Identifier: GPL-3.0-or-later
// Debug pictures of landmark detection (PNG): what a person looks at to judge at a glance
// whether each landmark is right.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/mesh.h"
#include "exofit/landmarks/detect_landmarks.h"

namespace exofit::landmarks {

// One debug picture, encoded.
struct DebugPicture {
  std::string name;                // file name, e.g. "coronal.png"
  int width = 0, height = 0;       // pixels
  std::vector<unsigned char> png;  // the PNG file's bytes
};

// The pictures writeDebugImages writes, in memory (same names, same rules). Errors:
// OutputWriteFailed (PNG encoding).
Result<std::vector<DebugPicture>> renderDebugImages(const Mesh& scanMm,
                                                    const LandmarkDiagnostics& diagnostics,
                                                    const std::optional<LandmarkResult>& result);

// Writes each picture into `dir` (created if missing) atomically under its name. Errors:
// OutputWriteFailed.
Status writeDebugPictures(const std::vector<DebugPicture>& pictures,
                          const std::filesystem::path& dir);

// Writes into `dir` (created if missing), each atomically:
//   coronal.png    the coronal silhouette, its contour, L1–L3 and P2–P4, P4′ ([PM18] Fig. 5b)
//   sternum.png    the relief of the sternum region R1, both SC bulges and P1
//   elbow.png      the shoulder rotation plane at the elbow: contour, arm edges, P9, P10, L6, A3,
//                  P11
//   axes_front.png, axes_side.png   a shaded render of the scan with the landmarks and A1–A5
// Pictures whose step did not run (detection failed earlier) are skipped; `result` may be absent
// then. Errors: OutputWriteFailed.
Status writeDebugImages(const Mesh& scanMm, const LandmarkDiagnostics& diagnostics,
                        const std::optional<LandmarkResult>& result,
                        const std::filesystem::path& dir);

}  // namespace exofit::landmarks
