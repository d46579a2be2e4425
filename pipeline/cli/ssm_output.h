// SPDX-License-Identifier: GPL-3.0-or-later
// `exofit ssm ... --out DIR`: the scissors links alone as printable parts — meshed, gated,
// checked for interference across θ2 on the meshes — written like `exofit cadgen` writes parts.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"
#include "exofit/cadgen/scissors_mechanism.h"

namespace exofit::cli {

struct SsmOutputOptions {
  double voxelMm = 0.3;           // level-set resolution of the links
  std::string material = "316l";  // [C19] printed its links in steel
  double minWallMm = 2.0;         // wall kept around bores and checked by the gate
};

// Builds and writes the links of `design` (at the neutral pose θ2 = 90°, or mid-range when 90°
// lies outside the limits) to `dir`; prints the summary (or --json). Returns the exit code.
// With --json the document is `analysisJson` plus "parts" (the written set) and "scissors".
int writeSsmParts(const cadgen::ScissorsDesign& design, const std::string& dir,
                  const SsmOutputOptions& options, const CommonOptions& common,
                  nlohmann::json analysisJson);

}  // namespace exofit::cli
