// SPDX-License-Identifier: GPL-3.0-or-later
// parts.json ("exofit.parts", schema version 1; docs/formats.md): what cadgen made for one
// subject — per part its role, file, volume, mass, bounding box, measured walls, the gate's
// criteria, the fit statistics and the bores — and the run's options.
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/part_report.h"

namespace exofit::io {

inline constexpr int kPartsSchemaVersion = 1;

// The manifest as a JSON text (lengths mm, angles deg, volumes cm³, masses g).
std::string partsToJson(const PartsManifest& manifest);

// One part's gate report as a JSON text (the document `exofit check --json` prints).
std::string gateToJson(const GateReport& gate);

// Writes parts.json atomically. Errors: OutputWriteFailed.
Status writePartsJson(const std::filesystem::path& path, const PartsManifest& manifest);

}  // namespace exofit::io
