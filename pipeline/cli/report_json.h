// SPDX-License-Identifier: GPL-3.0-or-later
// JSON and text forms of core reports, shared by the commands that print them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "exofit/core/mesh.h"
#include "exofit/core/mesh_validation.h"

namespace exofit::cli {

// {"min": [x,y,z], "max": [...], "size": [...]} in mm.
nlohmann::json boundingBoxJson(const Vertices& points);

// Every field of the validation report; lengths mm, area mm², volume mm³.
nlohmann::json validationJson(const ValidationReport& report);

// Human-readable lines of the report, one finding per line, defects marked.
std::string validationText(const ValidationReport& report);

}  // namespace exofit::cli
