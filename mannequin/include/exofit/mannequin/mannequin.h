// SPDX-License-Identifier: GPL-3.0-or-later
// The parametric mannequin: a closed, smooth upper body in the scan posture of spec §1 with its
// ground truth (docs/mannequin.md). An implicit surface of blended anatomical primitives,
// meshed with OpenVDB. Lengths mm, angles radians.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/core/subject_truth.h"
#include "exofit/mannequin/anthropometry.h"

namespace exofit::mannequin {

// The scanned arm's posture (spec §1 protocol: abduction 30–40°, elbow 80–100°, internal
// rotation 0–20°).
struct MannequinPose {
  double abductionRad = 0.610865238;         // 35°: humerus from hanging, in the coronal plane
  double elbowFlexionRad = 1.570796327;      // 90°: angle between upper-arm and forearm axes
  double internalRotationRad = 0.174532925;  // 10°: humeral rotation, forearm toward the trunk
};

// Accepted pose range; outside the protocol range a warning is given, outside this an error.
inline constexpr double kMaxAbductionDeg = 80.0;      // 0–80°
inline constexpr double kMaxElbowFlexionDeg = 130.0;  // 20–130°
inline constexpr double kMinElbowFlexionDeg = 20.0;
inline constexpr double kMaxInternalRotationDeg = 45.0;  // −30–45°
inline constexpr double kMinInternalRotationDeg = -30.0;

// Voxel sizes the mesher accepts, mm.
inline constexpr double kMinResolutionMm = 0.5;
inline constexpr double kMaxResolutionMm = 3.0;

struct MannequinOptions {
  Anthropometry body;                   // measurements (preset and --set already applied)
  MannequinPose pose;                   // the scanned arm's posture
  Side side = Side::Right;              // the scanned arm
  double resolutionMm = 1.0;            // voxel size of the mesher, 0.5–3 mm
  std::optional<std::uint64_t> seed;    // small random shape variation; nullopt: none
  std::vector<std::string> fixedKeys;   // measurements the seed must not vary (set by hand)
  std::string subjectId = "mannequin";  // copied into the truth
  std::map<std::string, std::string> provenance;  // e.g. {"command", …}, copied into the truth
};

// Warnings for a pose outside the protocol range (one sentence each); empty inside it.
std::vector<std::string> poseWarnings(const MannequinPose& pose);

// Checks options before any work. Errors: InvalidArgument (pose outside the accepted range,
// resolution outside 0.5–3 mm, measurements that contradict each other, e.g. a clavicle
// shorter than the GH drop below the SC joint), each naming the value and the accepted range.
Status checkOptions(const MannequinOptions& options);

class MannequinModel;

// A built mannequin: its implicit surface and its ground truth, no mesh yet.
class MannequinModel {
 public:
  // Builds and calibrates the model (circumferences and chest sizes are matched to the
  // measurements on the implicit surface). Errors: as checkOptions.
  static Result<MannequinModel> build(const MannequinOptions& options);

  ~MannequinModel();
  MannequinModel(MannequinModel&&) noexcept;
  MannequinModel& operator=(MannequinModel&&) noexcept;

  // Signed distance-like value at a point of the mesh frame, mm: negative inside, zero on the
  // skin, about the distance to it nearby.
  double signedDistanceMm(const Eigen::Vector3d& meshPointMm) const;
  // A box (mesh frame) that holds the whole body.
  Eigen::AlignedBox3d boundsMm() const;
  // Ground truth in the mesh frame (docs/mannequin.md); `generator` and provenance included.
  const SubjectTruth& truth() const;
  // The options it was built from, with the seed's variation applied to the measurements.
  const MannequinOptions& options() const;
  // Warnings collected while building (pose outside protocol, implausible measurements).
  const std::vector<std::string>& warnings() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit MannequinModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// How the implicit surface was meshed.
struct MeshingStats {
  double resolutionMm = 0.0;
  long long activeVoxels = 0;       // narrow-band voxels evaluated into the grid
  long long evaluations = 0;        // primitive evaluations while filling the grid
  double fillSeconds = 0.0;         // filling the level set
  double meshSeconds = 0.0;         // OpenVDB volumeToMesh, triangulation and the closedness check
  double triangulateSeconds = 0.0;  // of which volumeToMesh and triangulation
};

// Meshes the model's surface at `resolutionMm` (0.5–3 mm) with OpenVDB. The mesh is closed,
// manifold and oriented outward. Errors: InvalidArgument (resolution), ProcessingFailed (the
// surface broke into pieces or is not closed: the measurements detach a part; the message
// says which check failed).
Result<Mesh> meshMannequin(const MannequinModel& model, double resolutionMm,
                           const ProgressCallback& progress = {}, MeshingStats* stats = nullptr);

// A mannequin's mesh and truth.
struct Mannequin {
  Mesh mesh;                          // mesh frame (docs/mannequin.md), mm
  SubjectTruth truth;                 // same frame
  std::vector<std::string> warnings;  // as MannequinModel::warnings
  MeshingStats stats;
};

// Builds the model and meshes it at options.resolutionMm. Errors: as MannequinModel::build
// and meshMannequin.
Result<Mannequin> makeMannequin(const MannequinOptions& options,
                                const ProgressCallback& progress = {});

}  // namespace exofit::mannequin
