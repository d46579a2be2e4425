// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/scan_simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "exofit/core/mesh_validation.h"
#include "exofit/mannequin/ray_caster.h"
#include "scan_mesh_repair.h"
#include "scan_noise.h"
#include "scan_path.h"
#include "tsdf_fusion.h"

namespace exofit::mannequin {

namespace {

using detail::CameraPose;
using detail::drawKey;
using detail::gaussian;
using detail::RangeImage;
using detail::splitMix64;
using detail::uniformOpen;

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr long long kMaxViews = 20000;  // ten times a whole body's default path

Status checkOptions(const ScanSimulatorOptions& o) {
  auto bad = [](std::string_view name, double value, std::string_view allowed) {
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("scan simulator: {} = {} is out of range; use {}", name, value, allowed));
  };
  auto inRange = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  if (!inRange(o.spacingMm, 0.5, 10.0))
    return bad("spacing", o.spacingMm, "0.5–10 mm (1–3 typical)");
  if (!inRange(o.noiseMm, 0.0, 10.0)) return bad("noise", o.noiseMm, "0–10 mm");
  if (!inRange(o.noiseCorrelationMm, 0.0, 1000.0))
    return bad("noise correlation length", o.noiseCorrelationMm, "0–1000 mm");
  if (!inRange(o.minRangeMm, 50.0, 5000.0)) return bad("minimum range", o.minRangeMm, "50–5000 mm");
  if (!inRange(o.maxRangeMm, o.minRangeMm, 10000.0))
    return bad("maximum range", o.maxRangeMm, "a value above the minimum range, up to 10000 mm");
  if (!inRange(o.standoffMm, o.minRangeMm, o.maxRangeMm))
    return bad("standoff", o.standoffMm, "a distance inside the scanner's depth range");
  if (!inRange(o.horizontalFovDeg, 1.0, 120.0) || !inRange(o.verticalFovDeg, 1.0, 120.0))
    return bad("field of view", std::max(o.horizontalFovDeg, o.verticalFovDeg), "1–120°");
  if (!inRange(o.maxIncidenceDeg, 1.0, 89.0))
    return bad("maximum incidence", o.maxIncidenceDeg, "1–89°");
  if (!inRange(o.azimuthStepDeg, 1.0, 120.0))
    return bad("azimuth step", o.azimuthStepDeg, "1–120°");
  if (!inRange(o.helixRiseMm, 1.0, 5000.0)) return bad("helix rise", o.helixRiseMm, "1–5000 mm");
  if (o.armRingStepMm != 0.0 && !inRange(o.armRingStepMm, 10.0, 1000.0))
    return bad("arm ring step", o.armRingStepMm, "0 (no arm pass) or 10–1000 mm");
  if (!inRange(o.armAzimuthStepDeg, 5.0, 120.0))
    return bad("arm azimuth step", o.armAzimuthStepDeg, "5–120°");
  if (!inRange(o.armHandReachMm, 0.0, 500.0))
    return bad("arm pass reach past the wrist", o.armHandReachMm, "0–500 mm");
  if (o.sweepPitchesDeg.empty())
    return fail(ErrorCode::InvalidArgument,
                "scan simulator: the path needs at least one sweep pitch");
  for (double pitch : o.sweepPitchesDeg)
    if (!inRange(pitch, -80.0, 80.0)) return bad("sweep pitch", pitch, "−80–80°");
  if (!inRange(o.pathExtraBelowMm, 0.0, 5000.0) || !inRange(o.pathExtraAboveMm, 0.0, 5000.0))
    return bad("path extension", std::max(o.pathExtraBelowMm, o.pathExtraAboveMm), "0–5000 mm");
  if (!inRange(o.bottomTrimMm, 0.0, 5000.0)) return bad("bottom trim", o.bottomTrimMm, "0–5000 mm");
  if (!inRange(o.headCropAboveScMm, -1000.0, 1000.0) ||
      !inRange(o.chestCropBelowScMm, -1000.0, 1000.0))
    return bad("crop plane offset", std::max(o.headCropAboveScMm, o.chestCropBelowScMm),
               "−1000–1000 mm");
  if (!inRange(o.maxFilledHolePerimeterMm, 0.0, 1e4))
    return bad("largest filled hole perimeter", o.maxFilledHolePerimeterMm, "0–10000 mm");
  if (!inRange(o.minPieceAreaFraction, 0.0, 1.0))
    return bad("minimum piece area fraction", o.minPieceAreaFraction, "0–1");
  if (!inRange(o.maxTranslationMm, 0.0, 1e5))
    return bad("maximum translation", o.maxTranslationMm, "0–100000 mm");
  return {};
}

// The range image seen from `pose`: a pixel grid whose pitch gives `spacingMm` on a surface
// facing the camera at the standoff distance, depths with Gaussian noise along each ray, and no
// return where the ray misses, meets the surface beyond the incidence limit or leaves the range.
RangeImage captureRangeImage(const RayCaster& caster, const CameraPose& pose, int view,
                             const ScanSimulatorOptions& o, const detail::DepthErrorField* field,
                             ScanSimulationReport& report, std::vector<RangeSample>* samples) {
  RangeImage image;
  image.centreMm = pose.centreMm;
  image.axes = pose.axes;
  image.pitch = o.spacingMm / o.standoffMm;
  const double halfWidth = std::tan(0.5 * o.horizontalFovDeg * kDegree);
  const double halfHeight = std::tan(0.5 * o.verticalFovDeg * kDegree);
  image.width = std::max(1, static_cast<int>(std::floor(2.0 * halfWidth / image.pitch)) + 1);
  image.height = std::max(1, static_cast<int>(std::floor(2.0 * halfHeight / image.pitch)) + 1);
  image.x0 = -0.5 * (image.width - 1) * image.pitch;
  image.y0 = -0.5 * (image.height - 1) * image.pitch;
  const size_t pixels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  image.rangeMm.assign(pixels, std::numeric_limits<float>::quiet_NaN());
  image.weight.assign(pixels, 0.0f);

  Vertices directions(static_cast<Eigen::Index>(pixels), 3);
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i)
      directions.row(j * image.width + i) = image.rayDirection(i, j).transpose();
  const std::vector<std::optional<RayHit>> hits = caster.firstHits(pose.centreMm, directions);
  report.raysCast += static_cast<long long>(pixels);

  const double minCosine = std::cos(o.maxIncidenceDeg * kDegree);
  std::vector<size_t> accepted;
  for (size_t p = 0; p < pixels; ++p) {
    if (!hits[p]) continue;
    const Eigen::Vector3d direction = directions.row(static_cast<Eigen::Index>(p)).transpose();
    const double cosine = -direction.dot(caster.faceNormal(hits[p]->face));
    if (cosine < minCosine) {  // too oblique, or the back of a surface
      ++report.rejectedIncidence;
      continue;
    }
    const double range = hits[p]->distanceMm;
    if (range < o.minRangeMm || range > o.maxRangeMm) {
      ++report.rejectedRange;
      continue;
    }
    accepted.push_back(p);
    image.weight[p] = static_cast<float>(cosine);
  }
  // The depth error: the correlated field at the true surface point (the same for every view
  // that sees the point), or an independent draw per sample.
  Eigen::VectorXd error(static_cast<Eigen::Index>(accepted.size()));
  if (field) {
    Vertices truePoints(static_cast<Eigen::Index>(accepted.size()), 3);
    for (size_t a = 0; a < accepted.size(); ++a)
      truePoints.row(static_cast<Eigen::Index>(a)) = hits[accepted[a]]->pointMm.transpose();
    error = field->atPoints(truePoints);
  } else {
    for (size_t a = 0; a < accepted.size(); ++a)
      error[static_cast<Eigen::Index>(a)] =
          o.noiseMm * gaussian(drawKey(o.seed, detail::kSampleNoiseStream,
                                       (std::uint64_t(view) << 32) | accepted[a]));
  }
  for (size_t a = 0; a < accepted.size(); ++a) {
    const size_t p = accepted[a];
    const double measured = hits[p]->distanceMm + error[static_cast<Eigen::Index>(a)];
    image.rangeMm[p] = static_cast<float>(measured);
    if (samples)
      samples->push_back(RangeSample{
          .pointMm =
              pose.centreMm + measured * directions.row(static_cast<Eigen::Index>(p)).transpose(),
          .originMm = pose.centreMm,
          .view = view});
  }
  report.rangeSamples += static_cast<long long>(accepted.size());
  return image;
}

// Removes the faces with a vertex in a trimmed region (body frame, planes of the options).
Mesh cropScan(const Mesh& mesh, const SubjectTruth& truth, const detail::BodyExtent& extent,
              const ScanSimulatorOptions& o, long long& croppedFaces) {
  const Vertices body = transformPoints(truth.bodyFromMesh, mesh.vertices);
  const double scZ = (truth.bodyFromMesh * truth.joints.scMm).z();
  const double ghLateral = lateralSign(truth.side) * (truth.bodyFromMesh * truth.joints.ghMm).x();
  const bool cropHead = std::ranges::find(o.crop, CropRegion::Head) != o.crop.end();
  const bool cropChest = std::ranges::find(o.crop, CropRegion::BelowChest) != o.crop.end();
  std::vector<char> removed(static_cast<size_t>(mesh.vertexCount()), 0);
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v) {
    const double z = body(v, 2);
    const double lateral = lateralSign(truth.side) * body(v, 0);
    removed[static_cast<size_t>(v)] =
        (o.bottomTrimMm > 0.0 && z < extent.zLowMm + o.bottomTrimMm) ||
        (cropHead && z > scZ + o.headCropAboveScMm) ||
        (cropChest && z < scZ - o.chestCropBelowScMm && lateral < ghLateral);
  }
  Mesh out;
  out.vertices = mesh.vertices;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const bool cut = removed[static_cast<size_t>(mesh.faces(f, 0))] ||
                     removed[static_cast<size_t>(mesh.faces(f, 1))] ||
                     removed[static_cast<size_t>(mesh.faces(f, 2))];
    if (cut)
      ++croppedFaces;
    else
      kept.push_back(f);
  }
  out.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i)
    out.faces.row(static_cast<Eigen::Index>(i)) = mesh.faces.row(kept[i]);
  return out;
}

// A uniformly random rotation (normalised Gaussian quaternion) and translation.
Rigid3 randomRigid(std::uint64_t seed, double maxTranslationMm) {
  Eigen::Quaterniond q(gaussian(drawKey(seed, detail::kTransformStream, 0)),
                       gaussian(drawKey(seed, detail::kTransformStream, 1)),
                       gaussian(drawKey(seed, detail::kTransformStream, 2)),
                       gaussian(drawKey(seed, detail::kTransformStream, 3)));
  q.normalize();
  Eigen::Vector3d t;
  for (int k = 0; k < 3; ++k)
    t[k] = maxTranslationMm * (2.0 * uniformOpen(splitMix64(drawKey(seed, detail::kTransformStream,
                                                                    4 + std::uint64_t(k)))) -
                               1.0);
  return makeRigid(q.toRotationMatrix(), t);
}

std::string cropNames(const std::vector<CropRegion>& crop) {
  std::string names;
  for (CropRegion c : crop) {
    if (!names.empty()) names += ",";
    names += c == CropRegion::Head ? "head" : "below-chest";
  }
  return names.empty() ? "none" : names;
}

SubjectTruth scanTruth(const SubjectTruth& truth, const Rigid3& scanFromInput,
                       const ScanSimulatorOptions& o) {
  SubjectTruth out = transformTruth(truth, scanFromInput);
  out.meshUnit = o.outputUnit;
  out.generator = "exofit scan simulator";
  out.provenance["body_generator"] = truth.generator;
  out.provenance["scan_seed"] = std::to_string(o.seed);
  out.provenance["scan_crop"] = cropNames(o.crop);
  out.provenance["scan_frame"] = o.frame == ScanFrame::RandomRigid ? "random_rigid" : "input";
  out.parameters["scan_spacing_mm"] = o.spacingMm;
  out.parameters["scan_noise_mm"] = o.noiseMm;
  out.parameters["scan_noise_correlation_mm"] = o.noiseCorrelationMm;
  out.parameters["scan_standoff_mm"] = o.standoffMm;
  out.parameters["scan_max_incidence_deg"] = o.maxIncidenceDeg;
  out.parameters["scan_arm_ring_step_mm"] = o.armRingStepMm;
  return out;
}

}  // namespace

Result<SimulatedScan> simulateScan(const Mesh& bodyMm, const SubjectTruth& truth,
                                   const ScanSimulatorOptions& o) {
  if (Status ok = checkOptions(o); !ok) return std::unexpected(ok.error());
  if (bodyMm.vertexCount() < 4 || bodyMm.faceCount() < 2)
    return fail(ErrorCode::TooFewElements,
                "scan simulator: the body mesh has fewer than 4 vertices or 2 faces");
  if (!isProperRotation(truth.bodyFromMesh.linear(), 1e-6))
    return fail(ErrorCode::InvalidParameters,
                "scan simulator: the truth's body_from_mesh is not a rigid transform");
  const double extentMm = boundingBox(bodyMm.vertices).sizes().maxCoeff();
  if (!std::isfinite(extentMm) || extentMm > 2.0 * kBodyExtentMaxMm)
    return fail(ErrorCode::UnitsUndetermined,
                fmt::format("scan simulator: the body is {:.4g} mm across, larger than any person; "
                            "check the body's units (mm expected)",
                            extentMm));
  auto progress = [&](std::string_view stage, double fraction) {
    if (o.progress) o.progress(stage, fraction);
  };

  SimulatedScan scan;
  ScanSimulationReport& report = scan.report;
  progress("building ray tree", 0.0);
  const RayCaster caster(bodyMm);
  const detail::BodyExtent extent = detail::measureBodyExtent(bodyMm, truth.bodyFromMesh);
  if (const long long views =
          detail::plannedViewCount(extent, o) + detail::plannedArmViewCount(truth.joints, o);
      views > kMaxViews)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("scan simulator: the path would have {} views (at most {}); raise the "
                            "azimuth step or the helix rise",
                            views, kMaxViews));
  std::vector<CameraPose> path = detail::planScanPath(extent, truth.bodyFromMesh, caster, o);
  for (const CameraPose& pose : detail::planArmPath(truth.joints, caster, o)) path.push_back(pose);
  report.views = static_cast<int>(path.size());
  report.inputAreaMm2 = surfaceArea(bodyMm);

  // The band must hold the views' disagreement (±2σ) and a few voxels, so that the weighted mean
  // crosses zero cleanly.
  report.truncationMm = std::max(3.0 * o.spacingMm, 2.0 * o.noiseMm);
  detail::TsdfFusion fusion(o.spacingMm, report.truncationMm);
  std::optional<detail::DepthErrorField> field;
  if (o.noiseCorrelationMm > 0.0 && o.noiseMm > 0.0)
    field.emplace(o.noiseMm, o.noiseCorrelationMm, o.seed);
  std::vector<RangeSample>* samples = o.keepSamples == KeepSamples::Yes ? &scan.samples : nullptr;
  for (size_t v = 0; v < path.size(); ++v) {
    progress("scanning", double(v) / double(path.size()));
    const long long before = report.rangeSamples;
    const RangeImage image = captureRangeImage(caster, path[v], static_cast<int>(v), o,
                                               field ? &*field : nullptr, report, samples);
    if (report.rangeSamples == before) continue;
    ++report.viewsWithSamples;
    fusion.integrate(image);
    scan.cameraCentresMm.push_back(path[v].centreMm);
  }
  progress("scanning", 1.0);
  if (report.rangeSamples == 0)
    return fail(ErrorCode::ProcessingFailed,
                fmt::format("scan simulator: none of the {} views measured any surface (all rays "
                            "missed, were too oblique or out of range); check the body's units "
                            "(mm expected) and the truth's body frame",
                            report.views));
  report.fusedVoxels = fusion.voxelCount();

  progress("meshing", 0.0);
  const Mesh soup = fusion.extractObservedSurface(1e-3);
  const Mesh cropped = cropScan(soup, truth, extent, o, report.croppedFaces);
  progress("meshing", 0.5);
  detail::ScanRepairReport repair;
  Mesh mesh = repairScanMesh(cropped, o.minPieceAreaFraction, o.maxFilledHolePerimeterMm, repair);
  report.repairedFaces = repair.droppedDegenerateFaces + repair.duplicatedVertices;
  report.debrisFaces = repair.debrisFaces;
  report.filledHoles = repair.filledHoles;
  progress("meshing", 1.0);
  if (mesh.empty())
    return fail(ErrorCode::ProcessingFailed,
                "scan simulator: the reconstruction is empty after cropping; check the crop "
                "planes against the truth's joint centres and the body's units (mm expected)");

  scan.scanFromInput = o.frame == ScanFrame::RandomRigid ? randomRigid(o.seed, o.maxTranslationMm)
                                                         : Rigid3::Identity();
  scan.mesh = transformMesh(scan.scanFromInput, mesh);
  scan.truth = scanTruth(truth, scan.scanFromInput, o);
  const ValidationReport check = validateMesh(scan.mesh);
  report.pieces = check.components;
  report.holes = static_cast<int>(check.boundaryLoops.size());
  report.surfaceAreaMm2 = check.surfaceAreaMm2;
  return scan;
}

Mesh meshInUnit(const Mesh& meshMm, LengthUnit unit) {
  Mesh out = meshMm;
  out.vertices /= millimetresPer(unit);
  return out;
}

}  // namespace exofit::mannequin
