// SPDX-License-Identifier: GPL-3.0-or-later
// A multi-object 3MF: every part as its own named object, placed by a build item, unit
// millimetre — the assembly a slicer or CAD tool opens with all parts where they belong.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/transform.h"

namespace exofit::io {

// One object of the assembly.
struct AssemblyPart {
  std::string name;                       // object name shown by slicers
  const Mesh* mesh = nullptr;             // mm, in the part's own frame
  Rigid3 placement = Rigid3::Identity();  // assembly frame ← part frame
};

// Writes `parts` atomically as one 3MF (lib3mf). Errors: InvalidArgument (no parts, an empty
// mesh or more than 2³² vertices), OutputWriteFailed.
Status writeAssembly3mf(const std::filesystem::path& path, const std::vector<AssemblyPart>& parts);

}  // namespace exofit::io
