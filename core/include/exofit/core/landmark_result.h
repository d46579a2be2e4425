// SPDX-License-Identifier: GPL-3.0-or-later
// What landmark detection produces and consumes (spec §1–2): the options it ran with, the
// hand-placed overrides it honours, and the result (frame, landmarks P1–P11, axes A1–A5, joint
// centres, quality). Plain data, so io can write it and params can read it. Positions in mm in the
// input scan's frame unless a name says otherwise.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "exofit/core/anatomy.h"

namespace exofit {

// Which arm to analyse: found from the scan, or forced.
enum class SideRequest { Auto, Left, Right };

// The two readings of the garbled sentence that places P4 ([PM18] §3 (2), spec §2).
enum class P4Reading {
  Midpoint,  // (a) P4 = midpoint of P2–P3 on L3
  Vertical,  // (b) P4 = L2 ∩ the horizontal line through P3
};

// Which way L3 is turned from L2 about P2 ([PM18] says "clockwise" for a figure we cannot see).
enum class L3Sense {
  TowardShoulder,  // up and lateral, across the shoulder cap (the default)
  TowardNeck,      // up and medial
};

// Which part of the body the coronal projection for P2–P4 is made of.
enum class AxillaProjection {
  Anterior,  // only the surface in front of the coronal mid-plane: P2 is the anterior fold
  Full,      // the whole torso and upper arm (the fold that hangs lowest sets P2)
};

// Where the GH centre P4′ is taken on the line A2 (docs/landmarks.md, docs/accuracy.md).
enum class GhRule {
  DeltoidMidpoint,  // [PM18]: the midpoint of P5–P6, where A2 pierces the deltoid
  HumerusAxis,      // coronally the humeral axis's point nearest P4, in depth P5–P6's midpoint
};

// How the elbow centre P11 is placed on A3.
enum class ElbowRule {
  FoldLine,      // [PM18]: A3 ∩ L6, L6 through the fold corners P9 and P10
  AxesCrossing,  // where the humerus and forearm axes come closest, taken onto A3
};

// Where the wrist centre P8 is taken in the narrowest forearm section.
enum class WristRule {
  SectionCentroid,  // the centroid of the section's convex hull
  ForearmAxis,      // the point of the forearm axis (fitted to the forearm's sections) there
};

std::string_view p4ReadingName(P4Reading r);  // "midpoint" / "vertical"
std::optional<P4Reading> parseP4Reading(std::string_view text);
std::string_view l3SenseName(L3Sense s);  // "toward_shoulder" / "toward_neck"
std::optional<L3Sense> parseL3Sense(std::string_view text);
std::string_view axillaProjectionName(AxillaProjection p);  // "anterior" / "full"
std::optional<AxillaProjection> parseAxillaProjection(std::string_view text);
std::string_view ghRuleName(GhRule r);  // "deltoid_midpoint" / "humerus_axis"
std::optional<GhRule> parseGhRule(std::string_view text);
std::string_view elbowRuleName(ElbowRule r);  // "fold_line" / "axes_crossing"
std::optional<ElbowRule> parseElbowRule(std::string_view text);
std::string_view wristRuleName(WristRule r);  // "section_centroid" / "forearm_axis"
std::optional<WristRule> parseWristRule(std::string_view text);
std::string_view sideRequestName(SideRequest s);  // "auto" / "left" / "right"
std::optional<SideRequest> parseSideRequest(std::string_view text);

// How detection runs. Every choice the spec leaves open is a field here.
struct LandmarkOptions {
  SideRequest side = SideRequest::Auto;  // the scanned arm, or auto
  P4Reading p4 = P4Reading::Vertical;    // which reading of the P4 sentence (docs/accuracy.md)
  L3Sense l3 = L3Sense::TowardShoulder;  // sense of the 45° turn of L2
  AxillaProjection axilla = AxillaProjection::Anterior;  // what the coronal silhouette shows
  GhRule gh = GhRule::HumerusAxis;                       // where P4′ lies on A2 (measured best)
  ElbowRule elbow = ElbowRule::AxesCrossing;             // how P11 is placed on A3 (measured)
  WristRule wrist = WristRule::ForearmAxis;              // where P8 lies in its section
  // P4′'s depth on A2 as the fraction of the way from P6 (0, behind) to P5 (1, in front). The
  // spec's midpoint is 0.5. 0.56 (fitted on the 9 MakeHuman posed samples) measured better on
  // 30 other MakeHuman bodies and 50 virtual subjects, but is not the default yet: on
  // samples/subject_c it leaves the upper-arm link 2.96 mm thick at a ramp bend
  // (docs/landmarks.md, Choices).
  double ghDepthFraction = 0.5;
  double sampleSpacingMm = 4.0;    // working resolution of the surface sample, mm
  double silhouettePixelMm = 1.0;  // pixel size of the coronal projection, mm
  double scDepthMm = 20.0;         // SC joint centre behind the P1 skin point along A1, mm
  double bulgeScaleMm = 9.0;       // radius of the bony bulges looked for (SC, olecranon), mm
  double minConfidence = 0.3;      // below this a landmark is reported as low confidence
  double ringFraction = 0.5;  // where t is reported: fraction of GH → elbow (spec §3.1, mid-arm)
  std::optional<BodyFrame> givenFrame = std::nullopt;  // a user frame: skips frame detection
};

// Hand-placed landmark positions that replace detected ones (spec §2, last paragraph).
struct LandmarkOverrides {
  std::map<LandmarkId, Eigen::Vector3d> positionsMm;  // input scan frame, mm
  std::string source;                                 // file or tool they came from
};

// How good one landmark is.
struct LandmarkQuality {
  double confidence = 0.0;  // 0–1, see docs/landmarks.md for each landmark's formula
  std::string figure;       // what the figure is, e.g. "bulge contrast"
  double value = 0.0;       // the figure's value in `unit`
  std::string unit;         // "mm", "deg" or "" (a ratio)
};

// What the parameter stage needs from the scan besides joints and axes (spec §3.1).
struct ParameterMeasures {
  Eigen::Vector3d backPlateMm = Eigen::Vector3d::Zero();  // where A1 leaves the back, scan frame
  double ringFraction = 0.5;             // b1 / d3 at which upperArmHalfThicknessMm was measured
  double upperArmHalfThicknessMm = 0.0;  // t: farthest skin from A3 in the section normal to A3
  // t along the upper arm: (fraction of GH → elbow, half-thickness mm), fractions ascending.
  std::vector<std::pair<double, double>> halfThicknessProfile;
};

// t at `fraction` of GH → elbow, interpolated linearly in the profile (clamped to its ends);
// the measured t when the profile is empty.
double halfThicknessAt(const ParameterMeasures& m, double fraction);

// Overall outcome of detection.
enum class DetectionStatus {
  Ok,             // every landmark found with confidence ≥ minConfidence
  LowConfidence,  // all found, some below minConfidence (listed in warnings)
};
std::string_view detectionStatusName(DetectionStatus s);  // "ok" / "low_confidence"

// Everything detection found, in the input scan's frame (mm) unless stated.
struct LandmarkResult {
  BodyFrame frame;          // bodyFromScan (mm → mm), the side and frame confidence
  bool frameGiven = false;  // true when the frame came from the user (--frame)
  LandmarkSet landmarks;    // P1–P11, P4′
  std::map<LandmarkId, LandmarkQuality> quality;       // one entry per landmark
  AxisSet axes;                                        // A1–A5
  JointCentres joints;                                 // SC, GH (P4′), elbow (P11), wrist (P8)
  std::map<std::string, Eigen::Vector3d> auxiliaryMm;  // construction points (e.g. "P7_skin")
  std::optional<ParameterMeasures> parameterMeasures;  // back plate and t (absent in old files)
  DetectionStatus status = DetectionStatus::Ok;
  double overallConfidence = 0.0;     // the smallest landmark confidence, times the frame's
  std::vector<std::string> warnings;  // one line each, naming the landmark and the reason
  LandmarkOptions options;            // the options used
};

// The result after the scan was moved by `newFromOld` (mm): every point and axis follows and the
// frame becomes bodyFromScan · oldFromNew.
LandmarkResult transformLandmarkResult(const LandmarkResult& result, const Rigid3& newFromOld);

}  // namespace exofit
