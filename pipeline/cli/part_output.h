// SPDX-License-Identifier: GPL-3.0-or-later
// What `exofit cadgen` and `exofit ssm --out` print about a part set they wrote (the writing
// itself is pipeline::writePartSet).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/core/error.h"
#include "exofit/pipeline/part_design.h"

namespace exofit::cli {

using pipeline::allPartsPassed;
using pipeline::writePartSet;

// The --json document of a written part set.
nlohmann::json partSetJson(const std::filesystem::path& dir, const PartsManifest& manifest);

// Human-readable lines: one per part (gate, wall, fit), then the failures.
std::string partSetText(const std::filesystem::path& dir, const PartsManifest& manifest);

}  // namespace exofit::cli
