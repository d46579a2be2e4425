// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/part_gate.h"
#include "exofit/cadgen/scissors_parts.h"

namespace exofit::cadgen {

Result<PartSet> generateScissorsParts(const ScissorsDesign& design, const ScissorsPose& pose,
                                      const ScissorsPartsOptions& o,
                                      const ProgressCallback& progress) {
  Result<ScissorsLayout> layout = layoutScissors(design);
  if (!layout) return std::unexpected(layout.error());
  if (progress) progress("scissors links", 0.0);
  Result<std::vector<ScissorsPart>> parts =
      buildScissorsParts(*layout, pose, {.voxelMm = o.voxelMm});
  if (!parts) return std::unexpected(parts.error());
  if (progress) progress("scissors links", 0.6);

  PartSet set;
  PartsManifest& m = set.manifest;
  m.shoulder = "scissors";
  m.material = o.material;
  m.voxelMm = o.voxelMm;
  m.thicknessMm = design.layerThicknessMm;
  m.printerResolutionMm = o.printerResolutionMm;
  const ScissorsReport analytic = analyticContacts(*layout, pose);
  ScissorsReport report = o.meshInterference ? meshContacts(*layout, *parts, pose) : analytic;
  const std::string angular = fmt::format(
      "angular model: first contacts at θ2 = {} (folding, {}) and {} (stretching, {}) degrees",
      analytic.theta2MinContactDeg ? fmt::format("{:.2f}", *analytic.theta2MinContactDeg) : "none",
      analytic.minContactPair,
      analytic.theta2MaxContactDeg ? fmt::format("{:.2f}", *analytic.theta2MaxContactDeg) : "none",
      analytic.maxContactPair);
  m.scissors = report;
  for (ScissorsPart& p : *parts) {
    GeneratedPart g;
    g.mesh = std::move(p.mesh);
    PartRecord& r = g.record;
    r.name = p.name;
    r.role = p.role;
    r.bores = p.bores;
    r.gate = gatePart(
        g.mesh, {.minWallMm = design.minWallMm, .printerResolutionMm = o.printerResolutionMm});
    r.volumeCm3 = r.gate.volumeMm3.value_or(0.0) / 1000.0;
    r.massG = r.volumeCm3 * o.material.densityGPerCm3;
    const ScissorsLink& link = layout->links[std::size_t(p.linkIndex)];
    r.notes.push_back(
        fmt::format("layer {} (inner radius {:.1f} mm, {:.1f} mm thick); bearing {} "
                    "({}×{}×{} mm)",
                    link.layer, layout->layerInnerRadiusMm(link.layer), design.layerThicknessMm,
                    layout->bearing.name, layout->bearing.boreMm, layout->bearing.outerDiameterMm,
                    layout->bearing.widthMm));
    r.notes.push_back(angular);
    if (const GateCheck* f = r.gate.firstFailure())
      m.failures.push_back(fmt::format("{}: {} {}: {}", r.name, gateCriterionName(f->criterion),
                                       checkOutcomeName(f->outcome), f->detail));
    m.parts.push_back(r);
    set.parts.push_back(std::move(g));
  }
  if (progress) progress("scissors links", 1.0);
  return set;
}

}  // namespace exofit::cadgen
