// SPDX-License-Identifier: GPL-3.0-or-later
// The per-user parameters a designer builds from (spec §3.1, [PM18] Tables 1–3): the subject's
// dimensions, every Table 1 length, the kinematic base frame, joint ranges and rest angles,
// with the landmarks and axes they came from. Lengths mm, angles radians.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "exofit/core/anatomy.h"
#include "exofit/core/device_config.h"
#include "exofit/core/quality_flag.h"

namespace exofit {

// The lengths of [PM18] Table 1, mm. t is the radius of the A3 sliding ring (the upper-arm
// half-thickness); h1, t, e1, a1, a2 cancel out of the tracked point but place the joints.
struct ChainDimensions {
  double x1Mm = 0.0;  // J1 from the base origin, lateral
  double y1Mm = 0.0;  // J1 from the base origin, antero-posterior
  double z1Mm = 0.0;  // J1 from the base origin, vertical
  double c1Mm = 0.0;  // clavicle link: SC → GH in the coronal plane (= d1)
  double c2Mm = 0.0;  // J2 behind J1
  double h1Mm = 0.0;  // J4 lateral of GH along A4
  double h2Mm = 0.0;  // J2 → GH, anterior
  double b1Mm = 0.0;  // GH → A3 ring along the upper arm
  double b2Mm = 0.0;  // A3 ring → elbow (b1 + b2 = d3)
  double tMm = 0.0;   // A3 ring radius
  double e1Mm = 0.0;  // J5 lateral offset beyond the ring radius
  double a1Mm = 0.0;  // forearm link frame along the forearm
  double a2Mm = 0.0;  // forearm link frame toward the forearm axis
  double mMm = 0.0;   // elbow (A5) → tracked wrist point (= d4)
};

// [PM18] Table 2 (x1 0, y1 −14, z1 0, c1 172.55, c2 21.89, h2 101.23, b1 161.29, b2 91.79,
// m 200 mm); the lengths the table omits are 0.
ChainDimensions table2Dimensions();

// The subject dimensions Table 3 reads off a chain: d1 = c1, d2 = h2 − c2 + y1, d3 = b1 + b2,
// d4 = m, and t.
SubjectDimensions dimensionsOfChain(const ChainDimensions& chain);

// The kinematic base frame of spec §3 placed in the body frame: origin on the back plate,
// x lateral toward the scanned arm, y anterior, z superior. For a right arm it is the body
// frame translated; for a left arm also mirrored x → −x (so it is not a rigid transform).
struct KinematicBaseFrame {
  Eigen::Vector3d originBodyMm = Eigen::Vector3d::Zero();  // the back plate point, body frame
  Side side = Side::Right;
};

// A body-frame point in the base frame, mm.
Eigen::Vector3d toBaseFrame(const KinematicBaseFrame& frame, const Eigen::Vector3d& pointBodyMm);
// A base-frame point in the body frame, mm.
Eigen::Vector3d toBodyFrame(const KinematicBaseFrame& frame, const Eigen::Vector3d& pointBaseMm);
// A body-frame direction in the base frame (mirrored for a left arm, never translated).
Eigen::Vector3d directionToBaseFrame(const KinematicBaseFrame& frame,
                                     const Eigen::Vector3d& directionBody);
// The 4×4 homogeneous matrix body ← base (determinant −1 for a left arm).
Eigen::Matrix4d bodyFromBaseMatrix(const KinematicBaseFrame& frame);

// Everything params.json holds (docs/kinematics.md, docs/params.schema.json).
struct SubjectParameters {
  std::string subjectId;
  std::string sourceScanSha256;  // 64 lowercase hex digits, or empty when unknown
  std::string exofitVersion;     // the exofit that derived them
  std::string inputKind;         // "truth" or "landmarks": what the landmarks came from
  std::string inputFile;         // the input path as given (provenance), may be empty
  Side side = Side::Right;
  Rigid3 bodyFromSource = Rigid3::Identity();  // source (scan/mesh, mm) → body frame
  KinematicBaseFrame baseFrame;
  JointCentres jointsBody;  // SC, GH, elbow, wrist; body frame, mm
  AxisSet axesBody;         // A1–A5, body frame
  Eigen::Vector3d backPlateBodyMm = Eigen::Vector3d::Zero();  // where A1 leaves the back
  std::map<LandmarkId, Landmark> landmarks;         // the landmarks used, body frame (may be empty)
  SubjectDimensions dimensions;                     // d1–d4, t
  ChainDimensions chain;                            // every Table 1 length
  double ringInnerRadiusMm = 0.0;                   // t + clearance
  JointRanges jointRanges{};                        // absolute chain angles γ1…γ5
  JointAngles restAnglesRad = JointAngles::Zero();  // chain angles of the scan pose
  double noClavicleAngleRad = 0.0;                  // γ1 of the no-clavicle variant
  DeviceConfig device;                              // the configuration they were derived with
  std::vector<QualityFlag> qualityFlags;            // from the landmarks and from the derivation
};

// Checks a parameter set for what a reader must refuse: non-finite or non-positive lengths
// (d1–d4, c1, b1, b2, m, t in (0, 1500] mm), Table 3 identities broken by more than 1e-6 mm,
// ring radius below t, ranges with min ≥ max or beyond ±360°, rest angles beyond ±180°, a
// malformed SHA-256, an invalid device configuration. Error: InvalidParameters naming the field.
Status validateSubjectParameters(const SubjectParameters& parameters);

}  // namespace exofit
