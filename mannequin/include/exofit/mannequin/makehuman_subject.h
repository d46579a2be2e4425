// SPDX-License-Identifier: GPL-3.0-or-later
// A virtual subject from MakeHuman's assets: morph the hm08 body, pose the scanned arm, keep
// the skin ("body" group) and write down where its joints, landmarks and axes really are.
// Mesh frame: millimetres, MakeHuman's axes (+Y up, +Z anterior, +X the subject's LEFT), floor
// (the joint-ground helper) at y = 0, mid-sagittal plane x = 0; i.e. the posed samples' frame
// scaled by 1000. docs/makehuman.md defines every truth quantity.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/core/subject_truth.h"
#include "exofit/mannequin/makehuman_assets.h"
#include "exofit/mannequin/makehuman_morph.h"
#include "exofit/mannequin/makehuman_pose.h"

namespace exofit::mannequin {

// What body to build and how to pose it.
struct MakeHumanSubjectOptions {
  MakeHumanMacros macros = {};                    // macro sliders (age ≥ 0.5)
  std::vector<WeightedTarget> targets = {};       // extra targets with their weights
  std::vector<ModifierValue> modifiers = {};      // slider modifiers, each in [−1, 1]
  std::optional<ArmPose> pose = ArmPose{};        // nullopt: keep the rig's rest pose
  Side side = Side::Left;                         // the posed (scanned) arm
  std::string subjectId = "makehuman";            // name stored in the truth
  AnomalyPolicy anomaly = AnomalyPolicy::Refuse;  // the upstream height-target corner
};

// The body as a scanner would see it and its truth.
struct MakeHumanSubject {
  Mesh mesh;                                   // body group only, mm, mesh frame; vertex i = hm08 i
  SubjectTruth truth;                          // mesh frame, mm (docs/makehuman.md)
  std::vector<WeightedTarget> appliedTargets;  // every target with its weight, in order applied
  ArmJoints restJoints;                        // the posed side before posing, mm, mesh frame
  double groundDm = 0.0;                       // y of the joint-ground helper, MakeHuman units
  std::vector<std::string> warnings;           // pose or shape outside realistic ranges, …
};

// The realistic scan posture of spec §1 (outside it buildMakeHumanSubject warns), degrees.
inline constexpr double kScanAbductionMinDeg = 30.0, kScanAbductionMaxDeg = 40.0;
inline constexpr double kScanFlexionMinDeg = 80.0, kScanFlexionMaxDeg = 100.0;
inline constexpr double kScanRotationMinDeg = 0.0, kScanRotationMaxDeg = 20.0;

// Realistic adult statures need these height sliders (SOURCE.md); outside them: a warning.
inline constexpr double kRealisticHeightMale[2] = {0.3, 0.7};
inline constexpr double kRealisticHeightFemale[2] = {0.4, 0.65};

// MakeHuman → mesh frame: p_mm = 100 (p_dm − (0, groundDm, 0)).
Vertices toMeshFrameMm(const Vertices& verticesDm, double groundDm);

// The rotation of bodyFromMesh: body +x (subject's right) = −X, +y (anterior) = +Z,
// +z (up) = +Y; proper (det +1). The translation is zero: the body origin is the mesh origin.
Rigid3 makeHumanBodyFromMesh();

// Checks what can be checked without the assets: the macro sliders (as macroTargets), the
// modifier values and the pose limits of poseArm. Error: InvalidArgument naming the value.
Status validateMakeHumanOptions(const MakeHumanSubjectOptions& options);

// Builds, poses and measures one subject; `progress` hears "morph" (per target), "pose" and
// "truth". Errors: MalformedFile (a base mesh without hm08's vertex numbering, which the skin
// landmarks and loops need), InvalidArgument (parameters, targets, modifiers, pose), the read
// errors of the targets (naming the file), ProcessingFailed (a ray or section that misses the
// skin, e.g. after an extreme morph).
Result<MakeHumanSubject> buildMakeHumanSubject(const MakeHumanAssets& assets,
                                               const MakeHumanSubjectOptions& options,
                                               const ProgressCallback& progress = {});

// Varied but realistic options from `seed` (docs/makehuman.md lists the ranges): gender near 0
// or 1, 25–70 years, muscle, weight, height and proportions within the realistic ranges,
// random race mix, measure-* modifiers toward ANSUR II arm proportions, a scan pose inside
// spec §1's ranges and a random side. Never in the upstream anomaly corner. Same seed, same
// options, on every platform.
MakeHumanSubjectOptions randomMakeHumanOptions(std::uint64_t seed);

}  // namespace exofit::mannequin
