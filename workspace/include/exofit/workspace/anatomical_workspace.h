// SPDX-License-Identifier: GPL-3.0-or-later
// The anatomical workspace from motion capture ([PM18] §4): a back plate of three markers
// gives the reference frame, a wrist bracelet of four markers (corners of a square) gives the
// tracked point as the mean of the midpoints of its two diagonals; every frame's point, in the
// plate frame, joins the cloud. Positions in mm.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"
#include "exofit/core/marker_trajectories.h"
#include "exofit/core/mesh.h"
#include "exofit/core/transform.h"

namespace exofit::workspace {

// A signed axis of the body frame (core/anatomy.h: +x subject's right, +y anterior, +z up).
enum class BodyAxis { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };

std::string_view bodyAxisName(BodyAxis axis);                  // "+x", "-x", …
std::optional<BodyAxis> parseBodyAxis(std::string_view text);  // inverse of bodyAxisName

// How the plate markers define the reference frame.
//  Three markers A, B, C (a triangle): the origin is A; the direction B→C points along
//  `alongBC` (kept exactly); the direction from the line BC to A points along `towardA`
//  (orthogonalised); the third axis completes a right-handed frame. The paper's back plate
//  (a triangle with one vertex up) is A = top, B, C = bottom corners: alongBC +x, towardA +z.
//  A thorax triangle in the ISB manner (origin IJ, from mid PX–T8 to mid IJ–C7) is +z, +y.
//  One marker: the origin only; the lab's X and Y axes point along `labX` and `labY` (for
//  labs whose axes already follow the body, e.g. a seated subject facing the lab's +Y).
struct PlateDefinition {
  std::vector<std::string> markers = {};  // 3 (A, B, C) or 1 (origin)
  BodyAxis alongBC = BodyAxis::PlusZ;     // triangle: body axis of B→C
  BodyAxis towardA = BodyAxis::PlusY;     // triangle: body axis of line BC → A
  BodyAxis labX = BodyAxis::PlusX;        // one marker: body axis of the lab's +X
  BodyAxis labY = BodyAxis::PlusY;        // one marker: body axis of the lab's +Y
  Eigen::Vector3d originOffsetMm = Eigen::Vector3d::Zero();  // origin = A + this, body frame
};

// The tracked point. Four markers W1–W4 in order around the square (diagonals W1–W3 and
// W2–W4): the mean of both diagonal midpoints, or one midpoint when the other diagonal lost a
// marker. Two markers: their midpoint (one diagonal). One marker: that marker.
struct BraceletDefinition {
  std::vector<std::string> markers = {};  // 4, 2 or 1 labels
};

struct AnatomicalCloudOptions {
  PlateDefinition plate = {};
  BraceletDefinition bracelet = {};
  Side side = Side::Right;  // the recorded arm; a left arm's cloud is mirrored (x → −x) so the
                            // cloud is in the kinematic base frame (x lateral toward the arm)
};

// The cloud and what happened to every frame.
struct AnatomicalCloud {
  PointCloud cloud;                        // tracked points in the base frame, mm
  std::vector<Eigen::Index> frames;        // the source frame (0-based) of each point
  Eigen::Index framesTotal = 0;            // frames in the recording
  Eigen::Index framesMissingPlate = 0;     // skipped: a plate marker not seen (or collinear)
  Eigen::Index framesMissingBracelet = 0;  // skipped: no complete diagonal
  Eigen::Index framesOneDiagonal = 0;      // kept on one diagonal (four-marker bracelet only)
  double plateDistortionMm = 0.0;          // largest change of a plate side length from its median
  double diagonalGapMeanMm = 0.0;          // mean distance between the two diagonal midpoints
  double diagonalGapMaxMm = 0.0;           // largest such distance (bias of one-diagonal frames)
};

// The base frame of one frame's plate markers (lab positions, mm) as baseFromLab.
// Errors: InvalidArgument (markers or axes that do not define a frame), MissingData (the
// markers are collinear or coincide, so the frame is undefined).
Result<Rigid3> plateFrame(std::span<const Eigen::Vector3d> plateMarkersLabMm,
                          const PlateDefinition& plate, Side side);

// The tracked point of one frame from the bracelet markers (NaN entries = not seen) and the
// number of diagonals used (0 when none is complete; the point is then NaN).
std::pair<Eigen::Vector3d, int> braceletPoint(std::span<const Eigen::Vector3d> braceletLabMm);

// The anatomical cloud of a recording. Errors: InvalidArgument (wrong marker counts,
// ambiguous names, axes that do not define a frame), MissingData (a named marker is absent,
// or no frame has the plate and a bracelet diagonal; the message gives the counts).
Result<AnatomicalCloud> computeAnatomicalCloud(const MarkerTrajectories& trajectories,
                                               const AnatomicalCloudOptions& options);

// A known marker set: which markers play plate and bracelet, documented per dataset.
struct MarkerSetPreset {
  std::string_view name;         // e.g. "plug-in-gait-right"
  std::string_view description;  // where the markers sit and why they were chosen
  AnatomicalCloudOptions options;
};

// The presets exofit knows (docs/workspace.md explains each choice).
std::span<const MarkerSetPreset> markerSetPresets();

// The preset called `name`. Errors: InvalidArgument (unknown; the message lists the names).
Result<MarkerSetPreset> findMarkerSetPreset(std::string_view name);

// The first preset for `side` whose markers the recording has. Errors: MissingData (none
// fits; the message lists the labels and says to give --plate and --bracelet).
Result<MarkerSetPreset> detectMarkerSetPreset(const MarkerTrajectories& trajectories, Side side);

}  // namespace exofit::workspace
