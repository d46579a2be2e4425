// SPDX-License-Identifier: GPL-3.0-or-later
// Debug pictures of landmark detection (PNG): what a person looks at to judge at a glance
// whether each landmark is right.
#pragma once

#include <filesystem>
#include <optional>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/mesh.h"
#include "exofit/landmarks/detect_landmarks.h"

namespace exofit::landmarks {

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
