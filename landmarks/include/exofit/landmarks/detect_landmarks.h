// SPDX-License-Identifier: GPL-3.0-or-later
// From a body scan to the method's landmarks P1–P11, axes A1–A5 and joint centres (spec §1–2,
// [PM18] §3), with a quality figure per landmark and hand-placed overrides. The method as
// implemented, step by step, is in docs/landmarks.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"

namespace exofit::landmarks {

// A raster of values in a 2D view (row-major, NaN where empty); column = (u − uMinMm)/pixelMm,
// row = (vMaxMm − v)/pixelMm.
struct Image2 {
  int width = 0, height = 0;
  double uMinMm = 0.0, vMaxMm = 0.0, pixelMm = 1.0;
  std::vector<float> values;
};

// The coronal construction of P2–P4 ([PM18] Fig. 5b), in the working frame's (lateral, superior)
// coordinates, mm.
struct CoronalDiagnostics {
  Image2 silhouette;                     // 1 inside the projected silhouette
  std::vector<Eigen::Vector2d> contour;  // its outer contour (OpenCV)
  Eigen::Vector2d p2 = Eigen::Vector2d::Zero(), p3 = Eigen::Vector2d::Zero(),
                  p4 = Eigen::Vector2d::Zero();
  Eigen::Vector2d l3Direction = Eigen::Vector2d::Zero();  // unit
};

// The sternum region R1: relief (mm) of the anterior surface over (lateral, superior) and the
// two bulges found.
struct SternumDiagnostics {
  Image2 relief;
  Eigen::Vector2d bulgeScanned = Eigen::Vector2d::Zero(), bulgeOther = Eigen::Vector2d::Zero();
  double notchHeightMm = 0.0;  // superior coordinate of the jugular notch estimate
};

// The shoulder rotation plane at the elbow: in-plane coordinates (along A3 distal, toward the
// forearm), mm, origin at P7.
struct ElbowDiagnostics {
  Image2 silhouette;
  std::vector<Eigen::Vector2d> contour;
  Eigen::Vector2d p9 = Eigen::Vector2d::Zero(), p10 = Eigen::Vector2d::Zero(),
                  p11 = Eigen::Vector2d::Zero(), p4prime = Eigen::Vector2d::Zero(),
                  p8 = Eigen::Vector2d::Zero();
  std::vector<std::array<Eigen::Vector2d, 2>> edgeLines;  // the four fitted arm edges
};

// What the debug pictures show. The working frame is the body frame with x turned toward the
// scanned arm (a mirror image for a left arm): x lateral, y anterior, z superior, mm.
struct LandmarkDiagnostics {
  Eigen::Affine3d workFromScan = Eigen::Affine3d::Identity();
  CoronalDiagnostics coronal;
  SternumDiagnostics sternum;
  ElbowDiagnostics elbow;
  std::vector<std::string> frameNotes;  // what the frame confidence rests on
};

struct LandmarkDetection {
  LandmarkResult result;
  LandmarkDiagnostics diagnostics;
};

// The first step of detectLandmarks, the body frame with the scanned arm and the body part of
// every surface sample, kept between runs by the caller: it is most of the detection's time (the
// mid-sagittal plane search; measured by what a re-run saves: 1.1 of subject_a's 1.45 s, 7.1 of
// subject_c's 7.4 s) and depends on the scan and the options alone, not on the overrides. The
// caller keys it by those (exofit design: the scan's SHA-256, unit, side and the exofit build).
// `read` gives what `keep` was given last under the same key, or nothing; bytes that do not decode,
// or were made on another surface sample of the scan, are not used and the frame is found again.
struct BodyFrameMemo {
  std::function<std::optional<std::string>()> read;
  std::function<Status(const std::string& bytes)> keep;
};

// Finds the frame, the landmarks, the axes and the joint centres of `scanMm` (vertices in mm,
// any orientation). Overrides replace the detected landmark they name, and everything built on it
// is recomputed from the override. Errors (message names the landmark and the reason): NotABody,
// LandmarkNotFound, SideMismatch.
// `partial`, when given, receives the diagnostics of the steps that ran, also when one failed
// (so the debug pictures can show why).
Result<LandmarkDetection> detectLandmarks(const Mesh& scanMm, const LandmarkOptions& options = {},
                                          const LandmarkOverrides& overrides = {},
                                          const ProgressCallback& progress = {},
                                          LandmarkDiagnostics* partial = nullptr,
                                          const BodyFrameMemo* memo = nullptr);

}  // namespace exofit::landmarks
