// SPDX-License-Identifier: GPL-3.0-or-later
// The mannequin's anatomy: skeleton (joint centres and segment frames) from the measurements
// and the pose, and the soft-tissue primitives around it. Model frame: the body frame of
// core/anatomy.h (+x subject's right, +y anterior, +z up) with its origin at the model's
// jugular-notch reference (0, 0, 0); always built for a right scanned arm (a left mannequin is
// its mirror image).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "exofit/mannequin/anthropometry.h"
#include "exofit/mannequin/mannequin.h"
#include "mannequin_sdf.h"

namespace exofit::mannequin::detail {

// Multipliers of shape details that no measurement fixes; 1 without a seed.
struct ShapeFactors {
  double pectoral = 1.0;      // pectoral thickness
  double deltoid = 1.0;       // deltoid length along the arm
  double scBulge = 1.0;       // SC-joint bulge size
  double abdomen = 1.0;       // abdominal protrusion
  double trapezius = 1.0;     // upper-trapezius thickness (shoulder slope)
  double backFlatness = 1.0;  // how flat the back is across the shoulder blades
  double folds = 1.0;         // axillary-fold thickness
  double neck = 1.0;          // neck girth
  double olecranon = 1.0;     // olecranon and epicondyle prominence
  double backCurve = 1.0;     // thoracic kyphosis (upper-back depth)
  double foldHeight = 0.0;    // shift of the axillary folds along the arm, mm
  double armTaper = 1.0;      // elbow-end girth of the upper arm relative to its middle
};

// The factors drawn from `seed` (each 1 + σ·z, z a standard normal truncated to ±2.5; σ listed
// in docs/mannequin.md), or all neutral without a seed.
ShapeFactors shapeFactors(std::optional<std::uint64_t> seed);

// Multipliers found by calibration so that measured girths and chest sizes match the request.
struct Calibration {
  double upperArm = 1.0;    // upper-arm radii
  double forearm = 1.0;     // proximal forearm radii
  double wrist = 1.0;       // distal forearm radii
  double chestWidth = 1.0;  // torso half-width at chest level
  double chestDepth = 1.0;  // torso front and back extents at chest level
  double deltoid = 1.0;     // deltoid lateral radius
};

// One arm's joints and segment frames, model frame.
struct ArmSkeleton {
  Vec3 sc, gh, elbow, wrist;  // joint centres, mm
  // Columns: lateral, anterior, proximal (right-handed) of the upper arm; the same frame turned
  // by the elbow flexion for the forearm (its anterior column points to the thumb side).
  Eigen::Matrix3d upperArm, forearm;
  Vec3 distal() const { return -upperArm.col(2); }        // unit GH → elbow
  Vec3 forearmDistal() const { return -forearm.col(2); }  // unit elbow → wrist
};

// Heights and sizes the builder derived, model frame, mm.
struct Levels {
  double zChest = 0.0;              // chest breadth and depth level
  double zCut = 0.0;                // flat cut below the waist
  double zNeckTop = 0.0;            // top of the neck stump
  double acromionZ = 0.0;           // top of the acromion
  double upperArmMeanRadius = 0.0;  // C/2π of the requested upper-arm girth
};

struct Anatomy {
  ImplicitBody body;
  ArmSkeleton scanned;  // the right arm, posed
  ArmSkeleton hanging;  // the left arm, hanging (already mirrored to x < 0)
  Levels levels;
};

// The right-arm skeleton for a pose (abduction, flexion, internal rotation; radians).
ArmSkeleton armSkeleton(const Anthropometry& body, double abductionRad, double flexionRad,
                        double internalRotationRad);

// Which parts to build: the whole body, or the trunk with neck and shoulder girdle only (for
// measuring the chest as ANSUR does, arms excluded).
enum class Parts { All, TrunkOnly };

// Skeleton and primitives. `body` must have passed checkOptions.
Anatomy buildAnatomy(const Anthropometry& body, const MannequinPose& pose,
                     const ShapeFactors& shape, const Calibration& calibration,
                     Parts parts = Parts::All);

// The GH height below the SC joint centre implied by the measurements (negative = below), mm.
double ghDropMm(const Anthropometry& body);

}  // namespace exofit::mannequin::detail
