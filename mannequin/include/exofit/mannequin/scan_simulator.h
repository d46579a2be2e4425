// SPDX-License-Identifier: GPL-3.0-or-later
// The scan simulator: what a handheld structured-light scanner makes of a clean body mesh.
// Range images from a helical path of viewpoints around the standing subject (occluded surface
// stays unseen), depth noise along every viewing ray, volumetric fusion of the range images
// (a truncated signed distance field, as KinectFusion-style scanners do), a mesh extracted only
// where the scanner looked, optional crops, and a random rigid transform and output unit so that
// detectors cannot rely on the input frame. The model and every default: docs/scan_simulator.md.
#pragma once

#include <cstdint>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/core/subject_truth.h"
#include "exofit/core/units.h"

namespace exofit::mannequin {

// A part of the reconstruction the scan's user trims away, defined in the truth's body frame.
enum class CropRegion {
  Head,        // everything above the plane z = z(SC) + headCropAboveScMm
  BelowChest,  // everything below z = z(SC) − chestCropBelowScMm, except the scanned arm (the
               // part lateral to the sagittal plane through GH on the scanned side)
};

// Where the scan ends up.
enum class ScanFrame {
  RandomRigid,  // a uniformly random rotation and a translation of up to maxTranslationMm per axis
  Input,        // the input mesh's frame (no transform)
};

// Whether the raw range samples are returned (for tests and analysis; they are large).
enum class KeepSamples { No, Yes };

// The scanner, its path and the reconstruction. Defaults model a handheld structured-light
// scanner of the Artec Eva class (docs/scan_simulator.md says where each number comes from).
struct ScanSimulatorOptions {
  double spacingMm = 2.0;  // sample spacing on a surface facing the camera at the standoff
                           // distance, and the fusion voxel size; 0.5–10 (1–3 typical)
  double noiseMm = 1.0;    // σ of the Gaussian depth error of every raw sample, along its ray
  double noiseCorrelationMm = 10.0;  // correlation length of that error over the body: a point
                                     // is measured with the same error from every view; 0 makes
                                     // it independent per sample (fusion then averages it away)
  double standoffMm = 600.0;         // camera → surface at the centre of each view
  double minRangeMm = 400.0;         // nearest depth the scanner measures
  double maxRangeMm = 1000.0;        // farthest depth the scanner measures
  double horizontalFovDeg = 30.0;    // full field of view across the image
  double verticalFovDeg = 21.0;      // full field of view along the image
  double maxIncidenceDeg = 70.0;     // rays meeting the surface more obliquely return nothing
  double azimuthStepDeg = 24.0;      // turn between consecutive views around the subject
  double helixRiseMm = 150.0;        // height the path gains per turn, per sweep
  std::vector<double> sweepPitchesDeg = {0.0, -40.0, 35.0};  // one helical sweep per pitch;
                                                             // negative looks down
  // After the sweeps round the body, the operator may circle the scanned forearm: rings of
  // views round elbow → wrist and on over the hand (armHandReachMm), one ring every
  // armRingStepMm along it, a view every armAzimuthStepDeg round it, each aimed square at the
  // forearm's axis at the standoff from its surface. Without them a forearm held forward is
  // seen only from in front, nearer than the scanner's minimum range, and from the sides,
  // outside the field of view (the distal half came out with a third to two thirds of its
  // surface). 0 (the default, docs/scan_simulator.md says why) leaves the forearm to the sweeps.
  double armRingStepMm = 0.0;
  double armAzimuthStepDeg = 30.0;
  double armHandReachMm = 60.0;     // how far past the wrist the rings go
  double pathExtraBelowMm = 0.0;    // the path reaches this far below the body's lowest point
                                    // (0: surfaces facing the floor stay unseen, as when standing)
  double pathExtraAboveMm = 100.0;  // and this far above its highest point
  double bottomTrimMm = 6.0;        // the reconstruction is cut this far above the body's lowest
                                    // point (the cap of a cut torso, soles on the floor)
  std::vector<CropRegion> crop;     // further regions trimmed from the reconstruction
  double headCropAboveScMm = 60.0;  // head crop plane above the SC joint centre, body z
  double chestCropBelowScMm = 200.0;         // below-chest crop plane below the SC joint centre
  double minPieceAreaFraction = 0.02;        // pieces smaller than this share of the largest
                                             // piece's area are dropped as fusion debris
  double maxFilledHolePerimeterMm = 30.0;    // pinholes with a shorter rim are closed, as scanner
                                             // software does; 0 keeps every hole
  ScanFrame frame = ScanFrame::RandomRigid;  // where the output lies
  double maxTranslationMm = 1000.0;          // bound of the random translation, per axis
  LengthUnit outputUnit = LengthUnit::Millimetre;  // unit recorded for the output mesh file
  std::uint64_t seed = 1;                          // same seed, same scan (byte for byte)
  KeepSamples keepSamples = KeepSamples::No;       // return the raw range samples
  ProgressCallback progress;                       // stage and fraction, or empty
};

// One raw range sample in the input mesh's frame, before fusion.
struct RangeSample {
  Eigen::Vector3d pointMm;   // measured point (true hit + noise along the ray)
  Eigen::Vector3d originMm;  // camera centre of the view that measured it
  int view = 0;              // index of that view on the path
};

// Counts and figures of one simulated scan.
struct ScanSimulationReport {
  int views = 0;                    // viewpoints on the path
  int viewsWithSamples = 0;         // viewpoints that measured at least one point
  long long raysCast = 0;           // rays over all range images
  long long rangeSamples = 0;       // rays that returned a depth
  long long rejectedIncidence = 0;  // rays that hit the body beyond maxIncidenceDeg (or its back)
  long long rejectedRange = 0;      // rays that hit outside [minRangeMm, maxRangeMm]
  double truncationMm = 0.0;        // half-width of the fused signed-distance band
  long long fusedVoxels = 0;        // voxels the range images updated
  long long croppedFaces = 0;       // triangles removed by the crops
  long long repairedFaces = 0;      // triangles dropped or split to make the mesh edge-manifold
  long long debrisFaces = 0;        // triangles in dropped small pieces
  int filledHoles = 0;              // pinholes closed
  int pieces = 0;                   // connected surface pieces of the output
  int holes = 0;                    // boundary loops of the output (holes and rims)
  double surfaceAreaMm2 = 0.0;      // of the output
  double inputAreaMm2 = 0.0;        // of the input body
};

// The simulated scan.
struct SimulatedScan {
  Mesh mesh;                                     // reconstruction in the output frame, mm
  SubjectTruth truth;                            // the truth in the output frame, mm; meshUnit set
  Rigid3 scanFromInput = Rigid3::Identity();     // input mesh frame → output frame, mm
  std::vector<Eigen::Vector3d> cameraCentresMm;  // the path, in the input frame
  std::vector<RangeSample> samples;              // raw samples (KeepSamples::Yes only), input frame
  ScanSimulationReport report;
};

// Simulates a scan of `bodyMm` (a clean body mesh in mm, ideally closed) whose truth `truth`
// gives the body frame, the side and the joint centres (for the crops). Errors: InvalidArgument
// (an option out of range, naming it), TooFewElements (an empty body), ProcessingFailed (the
// scanner saw nothing: the path misses the body, or every ray was rejected).
Result<SimulatedScan> simulateScan(const Mesh& bodyMm, const SubjectTruth& truth,
                                   const ScanSimulatorOptions& options = {});

// The mesh's vertices divided by the millimetres per `unit`: the numbers to write to a file
// whose unit is `unit`.
Mesh meshInUnit(const Mesh& meshMm, LengthUnit unit);

}  // namespace exofit::mannequin
