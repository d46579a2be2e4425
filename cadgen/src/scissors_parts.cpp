// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/scissors_parts.h"

#include <fmt/format.h>

#include <cmath>

#include "exofit/cadgen/mesh_queries.h"

namespace exofit::cadgen {

namespace {

std::string roleOf(const ScissorsLink& link) {
  if (!link.mount) return "scissors_link";
  return link.layer == 3 ? "scissors_base_mount" : "scissors_end_mount";
}

Rigid3 rotation(const Eigen::Matrix3d& r) {
  Rigid3 t = Rigid3::Identity();
  t.linear() = r;
  return t;
}

}  // namespace

Result<std::vector<ScissorsPart>> buildScissorsParts(const ScissorsLayout& layout,
                                                     const ScissorsPose& pose,
                                                     const MeshingOptions& meshing) {
  std::vector<ScissorsPart> parts;
  for (std::size_t i = 0; i < layout.links.size(); ++i) {
    const int index = static_cast<int>(i);
    const ImplicitSolid solid{.signedDistanceMm = linkDistance(layout, index, pose),
                              .boundsMm = linkBounds(layout, index, pose)};
    Result<Mesh> mesh = meshImplicit(solid, meshing);
    if (!mesh) return std::unexpected(withContext(mesh.error(), layout.links[i].name));
    parts.push_back({index, layout.links[i].name, roleOf(layout.links[i]), std::move(*mesh),
                     linkBores(layout, index, pose)});
  }
  return parts;
}

ScissorsReport meshContacts(const ScissorsLayout& layout, const std::vector<ScissorsPart>& parts,
                            const ScissorsPose& pose, double tolerance) {
  ScissorsReport r;
  r.rhombi = layout.design.rhombi;
  r.alphaDeg = layout.design.alphaRad * 180.0 / std::numbers::pi;
  r.betaDeg = layout.design.betaRad * 180.0 / std::numbers::pi;
  r.sphereRadiusMm = layout.design.innerRadiusMm;
  r.theta2MinFormulaDeg = theta2MinFormulaRad(layout.design) * 180.0 / std::numbers::pi;
  r.theta2MaxFormulaDeg = theta2MaxFormulaRad(layout.design) * 180.0 / std::numbers::pi;
  r.method = "mesh";
  std::vector<CollisionMesh> solids;
  solids.reserve(parts.size());
  for (const ScissorsPart& p : parts) solids.emplace_back(p.mesh);
  // Every pair of parts is tested: parts joined at a joint lie on neighbouring layers with a
  // radial gap, so any shared material is a real interference.
  auto overlapAt = [&](double theta2) -> std::string {
    ScissorsPose to = pose;
    to.theta2Rad = theta2;
    std::vector<Eigen::Matrix3d> motion;
    for (const ScissorsPart& p : parts) motion.push_back(linkMotion(layout, p.linkIndex, pose, to));
    for (std::size_t i = 0; i < parts.size(); ++i)
      for (std::size_t j = i + 1; j < parts.size(); ++j)
        if (solids[i].overlaps(solids[j], rotation(motion[i].transpose() * motion[j])))
          return parts[i].name + " / " + parts[j].name;
    return {};
  };
  if (!overlapAt(pose.theta2Rad).empty()) return r;
  const double step = std::numbers::pi / 180.0;
  const double top = 2.0 * layout.design.alphaRad * layout.design.rhombi;
  for (int direction : {-1, +1}) {
    double inside = pose.theta2Rad, outside = inside;
    bool found = false;
    while (true) {
      outside = inside + direction * step;
      if (outside <= 1e-6 || outside >= top - 1e-9) break;
      if (!overlapAt(outside).empty()) {
        found = true;
        break;
      }
      inside = outside;
    }
    if (!found) continue;
    while (std::abs(outside - inside) > tolerance) {
      const double mid = 0.5 * (inside + outside);
      (overlapAt(mid).empty() ? inside : outside) = mid;
    }
    const double at = 0.5 * (inside + outside) * 180.0 / std::numbers::pi;
    (direction < 0 ? r.theta2MinContactDeg : r.theta2MaxContactDeg) = at;
    (direction < 0 ? r.minContactPair : r.maxContactPair) = overlapAt(outside);
  }
  return r;
}

}  // namespace exofit::cadgen
