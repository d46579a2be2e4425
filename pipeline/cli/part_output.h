// SPDX-License-Identifier: GPL-3.0-or-later
// Writing a gated part set to an output folder, shared by `exofit cadgen` and `exofit ssm --out`:
// parts/NAME.stl (binary, mm) for every part that passed its gate, parts/NAME_gap.ply gap maps,
// assembly.3mf with every written part in place, and parts.json; plus the summaries printed.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/core/error.h"

namespace exofit::cli {

// Writes `set` under `dir` (created if missing) and fills each record's file fields. A part that
// failed its gate is not written as a final file; it stays in parts.json with its cause.
// Errors: OutputWriteFailed.
Status writePartSet(const std::filesystem::path& dir, cadgen::PartSet& set);

// The --json document of a written part set.
nlohmann::json partSetJson(const std::filesystem::path& dir, const PartsManifest& manifest);

// Human-readable lines: one per part (gate, wall, fit), then the failures.
std::string partSetText(const std::filesystem::path& dir, const PartsManifest& manifest);

// True when every part passed its gate and its fit check.
bool allPartsPassed(const PartsManifest& manifest);

}  // namespace exofit::cli
