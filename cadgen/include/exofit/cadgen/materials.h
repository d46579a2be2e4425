// SPDX-License-Identifier: GPL-3.0-or-later
// Printing materials and their densities, for the mass of each part (parts.json).
#pragma once

#include <span>
#include <string_view>

#include "exofit/core/error.h"
#include "exofit/core/part_report.h"

namespace exofit::cadgen {

// The catalogue: pa12 (SLS/MJF, the default), pla, petg, abs, pa11, tpu, 316l, ti64, alsi10mg.
std::span<const Material> materialCatalogue();

// The catalogue entry named `name` (case-insensitive). Error: InvalidArgument listing names.
Result<Material> findMaterial(std::string_view name);

}  // namespace exofit::cadgen
