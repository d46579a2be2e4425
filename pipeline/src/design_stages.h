// SPDX-License-Identifier: GPL-3.0-or-later
// The stages of exofit design (internal). Each stage has a key (what its result depends on)
// and a run function that reads its inputs from the output folder and writes its outputs there.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/pipeline/design.h"
#include "exofit/pipeline/stage_cache.h"

namespace exofit::pipeline::detail {

// File names inside the output folder.
inline constexpr const char* kLandmarksFile = "landmarks.json";
inline constexpr const char* kLandmarkPicturesDir = "landmarks";
inline constexpr const char* kParamsFile = "params.json";
inline constexpr const char* kWorkspaceDir = "workspace";
inline constexpr const char* kFitFile = "workspace/fit.json";
inline constexpr const char* kPartsDir = "parts";
inline constexpr const char* kPartsFile = "parts.json";
inline constexpr const char* kAssemblyFile = "assembly.3mf";
inline constexpr const char* kReportFile = "report.html";
inline constexpr const char* kLogFile = "log.txt";

// What every stage can see.
struct StageContext {
  const DesignOptions& options;
  std::filesystem::path outDir = {};
  std::string scanSha256 = {};
  // The version and, when the running executable can be read, the first digits of its SHA-256:
  // every stage key holds it, so a rebuilt exofit (same version, other code) recomputes.
  std::string build = {};
  ProgressCallback progress = {};  // fraction of the current stage

  // The scan in mm (read once, on first use). Errors: as io::readMesh.
  Result<const Mesh*> scanMm();

  std::optional<Mesh> scan_ = {};
  LengthUnit scanUnit = LengthUnit::Millimetre;  // the scan file's unit (after scanMm())
  bool scanUnitInferred = true;                  // false when given (--units) or stated in the file
};

// What a stage produced.
struct StageOutput {
  std::vector<std::filesystem::path> outputs = {};  // relative to the output folder
  std::string note = {};                            // one line for the log and the progress display
};

Result<StageKey> landmarksKey(StageContext& context);
Result<StageOutput> runLandmarksStage(StageContext& context);

Result<StageKey> paramsKey(StageContext& context);
Result<StageOutput> runParamsStage(StageContext& context);

Result<StageKey> workspaceKey(StageContext& context);
Result<StageOutput> runWorkspaceStage(StageContext& context);

Result<StageKey> partsKey(StageContext& context);
Result<StageOutput> runPartsStage(StageContext& context);

Result<StageKey> reportKey(StageContext& context, const DesignResult& soFar);
Result<StageOutput> runReportStage(StageContext& context, const DesignResult& soFar);

// The key figures of the folder's current files (whatever exists).
DesignFigures readFigures(const std::filesystem::path& outDir);

}  // namespace exofit::pipeline::detail
