// SPDX-License-Identifier: GPL-3.0-or-later
// The printability gate: every part exofit writes, and any STL a user hands to `exofit check`,
// must be a closed, edge-manifold, consistently oriented, self-intersection-free single solid
// with positive volume, walls at least as thick as requested and nothing thinner than the
// printer can make. Each criterion is measured and explained (docs/cadgen.md, "The gate").
#pragma once

#include "exofit/core/mesh.h"
#include "exofit/cadgen/mesh_queries.h"
#include "exofit/core/part_report.h"

namespace exofit::cadgen {

struct GateOptions {
  double minWallMm = 0.0;            // requested minimum wall; 0: no requirement (reported only)
  double printerResolutionMm = 0.4;  // thinnest wall or gap the printer can make
};

// Runs every criterion on `mesh` (mm). Never fails: a criterion that cannot be evaluated
// because an earlier one failed is Skipped, and the report does not pass. `thickness`, when
// given, receives the per-face walls and gaps the wall criteria measured (left empty when the
// mesh is not a valid solid and they were not measured).
GateReport gatePart(const Mesh& mesh, const GateOptions& options = {},
                    ThicknessSamples* thickness = nullptr);

// One line per criterion, e.g. "  closed               passed  no boundary edge".
std::string gateText(const GateReport& report);

}  // namespace exofit::cadgen
