// SPDX-License-Identifier: GPL-3.0-or-later
#include "ssm_output.h"

#include <fmt/format.h>

#include <numbers>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/materials.h"
#include "part_output.h"

namespace exofit::cli {

int writeSsmParts(const cadgen::ScissorsDesign& design, const std::string& dir,
                  const SsmOutputOptions& o, const CommonOptions& common,
                  nlohmann::json analysisJson) {
  const Result<Material> material = cadgen::findMaterial(o.material);
  if (!material) return reportError(material.error(), common);
  cadgen::ScissorsDesign d = design;
  d.minWallMm = o.minWallMm;
  const double lo = cadgen::theta2MinFormulaRad(d), hi = cadgen::theta2MaxFormulaRad(d);
  const double neutral = 0.5 * std::numbers::pi;
  const cadgen::ScissorsPose pose{0.0, neutral > lo && neutral < hi ? neutral : 0.5 * (lo + hi),
                                  0.0};
  Result<cadgen::PartSet> set =
      cadgen::generateScissorsParts(d, pose, {.voxelMm = o.voxelMm, .material = *material},
                                    common.json ? ProgressCallback{} : terminalProgress());
  if (!set) return reportError(set.error(), common);
  if (Status s = writePartSet(dir, *set); !s) return reportError(s.error(), common);
  const bool ok = allPartsPassed(set->manifest);
  if (common.json) {
    nlohmann::json doc = std::move(analysisJson);
    doc["status"] = ok ? "ok" : "failed";
    doc["parts"] = partSetJson(dir, set->manifest);
    const ScissorsReport& r = *set->manifest.scissors;
    doc["scissors"] = {
        {"sphere_radius_mm", r.sphereRadiusMm},
        {"theta2_min_formula_deg", r.theta2MinFormulaDeg},
        {"theta2_max_formula_deg", r.theta2MaxFormulaDeg},
        {"theta2_min_contact_deg",
         r.theta2MinContactDeg ? nlohmann::json(*r.theta2MinContactDeg) : nlohmann::json(nullptr)},
        {"theta2_max_contact_deg",
         r.theta2MaxContactDeg ? nlohmann::json(*r.theta2MaxContactDeg) : nlohmann::json(nullptr)},
        {"min_contact", r.minContactPair},
        {"max_contact", r.maxContactPair}};
    printJson(doc);
  } else {
    fmt::print("{}", partSetText(dir, set->manifest));
  }
  return ok ? kExitOk : exitCodeFor(ErrorCode::PartFailedGate);
}

}  // namespace exofit::cli
