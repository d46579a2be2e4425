// SPDX-License-Identifier: GPL-3.0-or-later
// Design stages 1 and 2: landmarks (issue 4) and the per-user parameters (issue 5).
#include <fmt/format.h>

#include "design_stages.h"
#include "exofit/core/atomic_file.h"
#include "exofit/core/parameter_inputs.h"
#include "exofit/io/device_json.h"
#include "exofit/io/landmark_overrides_json.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/params_json.h"
#include "exofit/kinematics/parameter_derivation.h"
#include "exofit/landmarks/landmark_stage.h"
#include "exofit/pipeline/version.h"
#include "skin_cache.h"

namespace exofit::pipeline::detail {

namespace fs = std::filesystem;

namespace {

// What the detection reads: the scan, its unit, the side asked for and the build.
StageKey detectionKey(std::string_view name, const StageContext& c) {
  StageKey key(std::string{name});
  key.add("exofit", c.build).add("scan", c.scanSha256);
  key.add("units", c.options.units ? unitName(*c.options.units) : "auto");
  key.add("side", sideRequestName(c.options.side));
  return key;
}

}  // namespace

Result<StageKey> landmarksKey(StageContext& c) {
  StageKey key = detectionKey("landmarks", c);
  if (!c.options.overrides.empty())
    if (Status s = key.addFile("overrides", c.options.overrides); !s)
      return std::unexpected(s.error());
  return key;
}

Result<StageOutput> runLandmarksStage(StageContext& c) {
  auto scan = c.scanMm();
  if (!scan) return std::unexpected(scan.error());
  LandmarkOverrides overrides;
  if (!c.options.overrides.empty()) {
    std::string named;
    auto given = io::readOverrides(c.options.overrides, &named);
    if (!given) return std::unexpected(given.error());
    if (!named.empty() && named != c.scanSha256)
      return fail(ErrorCode::SchemaMismatch,
                  fmt::format("{}: the overrides were placed on another scan (scan_sha256 {}…, "
                              "this scan {}…); remove scan_sha256 to use them anyway",
                              c.options.overrides.string(), named.substr(0, 12),
                              c.scanSha256.substr(0, 12)));
    overrides = std::move(*given);
  }
  landmarks::LandmarkStageOptions stage;
  stage.detection.side = c.options.side;
  stage.unit = LengthUnit::Millimetre;  // io has scaled the scan already
  stage.overrides = overrides;
  stage.pictures = landmarks::DebugPictures::Files;
  stage.debugDir = c.outDir / kLandmarkPicturesDir;
  // The body frame depends on the scan and the detection options, not on the overrides: a
  // re-run after an override reads it back instead of searching the mid-sagittal plane again.
  const std::string frameDigest = detectionKey("body frame", c).digest();
  const fs::path frameFile = c.outDir / ".cache" / "body-frame.bin";
  constexpr std::string_view kFrameMagic = "exofit-body-frame 1\n";
  bool frameRead = false, frameKept = false;
  if (c.options.useCache)
    stage.bodyFrame.read = [&] {
      std::optional<std::string> bytes = readKeptBytes(frameFile, kFrameMagic, frameDigest);
      frameRead = bytes.has_value();
      return bytes;
    };
  stage.bodyFrame.keep = [&](const std::string& bytes) {
    frameKept = true;
    return writeKeptBytes(frameFile, kFrameMagic, frameDigest, bytes);
  };
  auto found = landmarks::runLandmarkStage(**scan, stage, c.progress);
  if (!found) return std::unexpected(withContext(found.error(), c.options.scan.string()));

  io::LandmarksDocument doc{.result = found->result,
                            .scanFile = c.options.scan.string(),
                            .scanSha256 = c.scanSha256,
                            .scanUnit = c.scanUnit,
                            .scanUnitInferred = c.scanUnitInferred,
                            .generator = fmt::format("exofit {}", kVersion)};
  if (Status s = io::writeLandmarks(c.outDir / kLandmarksFile, doc); !s)
    return std::unexpected(s.error());
  StageOutput out;
  out.outputs.emplace_back(kLandmarksFile);
  for (const auto& picture : found->pictures)
    out.outputs.push_back(fs::path(kLandmarkPicturesDir) / picture.name);
  const LandmarkResult& r = found->result;
  out.note = fmt::format(
      "{} arm, {} landmarks, status {}, confidence {:.2f}{}", sideName(r.frame.side),
      r.landmarks.size(), detectionStatusName(r.status), r.overallConfidence,
      overrides.positionsMm.empty() ? ""
                                    : fmt::format(", {} overridden", overrides.positionsMm.size()));
  if (frameRead && !frameKept) out.note += "; body frame read from .cache";
  return out;
}

Result<StageKey> paramsKey(StageContext& c) {
  StageKey key("params");
  key.add("exofit", c.build);
  if (Status s = key.addFile("landmarks", c.outDir / kLandmarksFile); !s)
    return std::unexpected(s.error());
  if (!c.options.device.empty())
    if (Status s = key.addFile("device", c.options.device); !s) return std::unexpected(s.error());
  key.add("subject", c.options.subjectId);
  return key;
}

Result<StageOutput> runParamsStage(StageContext& c) {
  auto doc = io::readLandmarks(c.outDir / kLandmarksFile);
  if (!doc) return std::unexpected(doc.error());
  DeviceConfig device;
  if (!c.options.device.empty()) {
    auto read = io::readDeviceConfig(c.options.device);
    if (!read) return std::unexpected(read.error());
    device = *read;
  }
  auto inputs =
      parameterInputsFromLandmarks(doc->result, doc->scanSha256, device.ringPositionFraction);
  if (!inputs) return std::unexpected(inputs.error());
  inputs->subjectId =
      c.options.subjectId.empty() ? c.options.scan.stem().string() : c.options.subjectId;
  auto params = kinematics::computeSubjectParameters(*inputs, device);
  if (!params) return std::unexpected(params.error());
  params->exofitVersion = std::string(kVersion);
  params->inputFile = kLandmarksFile;
  if (Status s = io::writeParams(c.outDir / kParamsFile, *params); !s)
    return std::unexpected(s.error());
  StageOutput out;
  out.outputs.emplace_back(kParamsFile);
  const SubjectDimensions& d = params->dimensions;
  out.note = fmt::format("d1 {:.1f}, d2 {:.1f}, d3 {:.1f}, d4 {:.1f}, t {:.1f} mm; {} flags",
                         d.d1Mm, d.d2Mm, d.d3Mm, d.d4Mm, d.tMm, params->qualityFlags.size());
  return out;
}

}  // namespace exofit::pipeline::detail
