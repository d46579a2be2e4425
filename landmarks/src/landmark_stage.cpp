// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/landmarks/landmark_stage.h"

namespace exofit::landmarks {

Result<LandmarkStageOutput> runLandmarkStage(const Mesh& scan, const LandmarkStageOptions& options,
                                             const ProgressCallback& progress,
                                             std::vector<DebugPicture>* failurePictures) {
  if (options.pictures == DebugPictures::Files && options.debugDir.empty())
    return fail(ErrorCode::InvalidArgument,
                "debug pictures to files were asked for without a folder (set debugDir)");
  LandmarkStageOutput out;
  if (options.unit) {
    out.unit = UnitInference{*options.unit, 0.0, false};
    if (scan.vertexCount() > 0)
      out.unit.largestExtentInFileUnits =
          (scan.vertices.colwise().maxCoeff() - scan.vertices.colwise().minCoeff()).maxCoeff();
  } else {
    auto inferred = inferUnits(scan.vertices);
    if (!inferred) return std::unexpected(inferred.error());
    out.unit = *inferred;
  }
  Mesh scanMm = scan;
  scaleToMillimetres(scanMm.vertices, out.unit.unit);

  LandmarkDiagnostics partial;
  auto found = detectLandmarks(scanMm, options.detection, options.overrides, progress, &partial,
                               &options.bodyFrame);
  if (!found) {
    if (options.pictures != DebugPictures::None) {
      auto pictures = renderDebugImages(scanMm, partial, std::nullopt);
      if (pictures && options.pictures == DebugPictures::Files)
        (void)writeDebugPictures(*pictures, options.debugDir);
      if (pictures && failurePictures) *failurePictures = std::move(*pictures);
    }
    return std::unexpected(found.error());
  }
  out.result = std::move(found->result);
  out.diagnostics = std::move(found->diagnostics);
  if (options.pictures != DebugPictures::None) {
    auto pictures = renderDebugImages(scanMm, out.diagnostics, out.result);
    if (!pictures) return std::unexpected(pictures.error());
    out.pictures = std::move(*pictures);
    if (options.pictures == DebugPictures::Files)
      if (Status s = writeDebugPictures(out.pictures, options.debugDir); !s)
        return std::unexpected(s.error());
  }
  return out;
}

}  // namespace exofit::landmarks
