// SPDX-License-Identifier: GPL-3.0-or-later
// Ground truth of a virtual subject (mannequin, MakeHuman body or simulated scan): where its
// joints, landmarks and axes really are, in the frame of the mesh it describes, in mm.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "exofit/core/anatomy.h"
#include "exofit/core/units.h"

namespace exofit {

struct SubjectTruth {
  std::string subjectId;                              // free name, e.g. "male_p50_left"
  std::string generator;                              // what made it, e.g. "exofit mannequin 0.1.0"
  Side side = Side::Right;                            // the scanned (posed) arm
  LengthUnit meshUnit = LengthUnit::Millimetre;       // unit of the mesh file this truth describes
  Rigid3 bodyFromMesh = Rigid3::Identity();           // mesh coordinates (in mm) → body frame
  JointCentres joints;                                // mesh frame, mm
  std::map<LandmarkId, Eigen::Vector3d> landmarksMm;  // the landmarks the geometry defines
  std::optional<AxisSet> axes;                        // A1–A5, mesh frame
  std::optional<SubjectDimensions> dimensions;        // d1–d4, t
  std::map<std::string, Eigen::Vector3d> pointsMm;    // further named points (e.g. "back_plate")
  std::map<std::string, double> pose;                 // e.g. "abduction_deg", "elbow_flexion_deg"
  std::map<std::string, double> parameters;           // anthropometry and generator settings
  std::map<std::string, std::string> provenance;      // seed, command line, source files
};

// The same truth after the mesh was moved by `newFromOld` (mm): every point, axis and the body
// frame follow; dimensions and parameters are unchanged.
SubjectTruth transformTruth(const SubjectTruth& truth, const Rigid3& newFromOld);

}  // namespace exofit
