// SPDX-License-Identifier: GPL-3.0-or-later
// Motion-capture marker trajectories as plain data: what the mocap readers in io hand to the
// workspace module. Positions in mm in the file's (lab) frame; a missing marker is NaN.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/error.h"

namespace exofit {

// #frames × (3·#markers), row per frame, marker m at columns 3m…3m+2; NaN where not seen.
using MarkerPositions = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Every marker of a recording, frame by frame.
struct MarkerTrajectories {
  std::vector<std::string> labels;  // one per marker, as the file spells it (trimmed)
  MarkerPositions positionsMm;      // #frames × 3·#markers, mm, NaN = missing
  double frameRateHz = 0.0;         // frames per second (0 when the file does not say)
  long firstFrame = 1;              // the file's number of the first stored frame

  Eigen::Index frameCount() const { return positionsMm.rows(); }
  Eigen::Index markerCount() const { return static_cast<Eigen::Index>(labels.size()); }

  // Position of marker `marker` in frame `frame`, mm (NaN components when missing).
  Eigen::Vector3d position(Eigen::Index frame, Eigen::Index marker) const {
    return positionsMm.row(frame).segment<3>(3 * marker).transpose();
  }
  // True when all three coordinates of the marker are finite in that frame.
  bool visible(Eigen::Index frame, Eigen::Index marker) const {
    return positionsMm.row(frame).segment<3>(3 * marker).allFinite();
  }
};

// The index of the marker called `name`: an exact label match first, then a case-insensitive
// match of the label with any "Subject:" prefix removed (Vicon writes "Daphnee:STER").
// Errors: MissingData (no such marker; the message lists the labels present), InvalidArgument
// (the name matches several markers, e.g. two subjects with the same marker name).
Result<Eigen::Index> findMarker(const MarkerTrajectories& trajectories, std::string_view name);

// Number of frames in which marker `marker` is visible.
Eigen::Index visibleFrames(const MarkerTrajectories& trajectories, Eigen::Index marker);

}  // namespace exofit
