// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/parts_json.h"

#include "exofit/core/atomic_file.h"
#include "json_support.h"

namespace exofit::io {

namespace {

using detail::vec3Json;
using nlohmann::json;

json optionalJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json boxJson(const Eigen::AlignedBox3d& box) {
  if (box.isEmpty()) return nullptr;
  return {
      {"min", vec3Json(box.min())}, {"max", vec3Json(box.max())}, {"size", vec3Json(box.sizes())}};
}

json gateJson(const GateReport& g) {
  json checks = json::array();
  for (const GateCheck& c : g.checks)
    checks.push_back({{"criterion", std::string(gateCriterionName(c.criterion))},
                      {"outcome", std::string(checkOutcomeName(c.outcome))},
                      {"detail", c.detail},
                      {"measured", optionalJson(c.measured)},
                      {"required", optionalJson(c.required)}});
  return {{"passed", g.passed()},
          {"checks", checks},
          {"vertices", g.vertexCount},
          {"faces", g.faceCount},
          {"boundary_edges", g.boundaryEdges},
          {"non_manifold_edges", g.nonManifoldEdges},
          {"non_manifold_vertices", g.nonManifoldVertices},
          {"inconsistent_edges", g.inconsistentEdges},
          {"self_intersecting_pairs", g.selfIntersectingPairs},
          {"components", g.components},
          {"area_mm2", g.areaMm2},
          {"volume_mm3", optionalJson(g.volumeMm3)},
          {"min_wall_mm", optionalJson(g.minWallMm)},
          {"thinnest_mm", optionalJson(g.thinnestMm)},
          {"thin_faces", g.thinFaces},
          {"bounding_box_mm", boxJson(g.boundsMm)}};
}

json fitJson(const std::optional<FitStatistics>& f) {
  if (!f) return nullptr;
  return {{"passed", f->passed},
          {"target_gap_mm", f->targetGapMm},
          {"tolerance_mm", f->toleranceMm},
          {"required_fraction", f->requiredFraction},
          {"fraction_within_tolerance", f->fractionWithinTolerance},
          {"inner_area_mm2", f->innerAreaMm2},
          {"mean_mm", f->meanMm},
          {"p5_mm", f->p5Mm},
          {"p95_mm", f->p95Mm},
          {"min_mm", f->minMm},
          {"max_mm", f->maxMm}};
}

json boresJson(const std::vector<BoreRecord>& bores) {
  json out = json::array();
  for (const BoreRecord& b : bores)
    out.push_back({{"joint", b.joint},
                   {"kind", b.kind},
                   {"bearing", b.bearing},
                   {"diameter_mm", b.diameterMm},
                   {"depth_mm", b.depthMm},
                   {"axis_point_mm", vec3Json(b.axis.pointMm)},
                   {"axis_direction", vec3Json(b.axis.direction)}});
  return out;
}

json scissorsJson(const ScissorsReport& s) {
  return {{"rhombi", s.rhombi},
          {"alpha_deg", s.alphaDeg},
          {"beta_deg", s.betaDeg},
          {"sphere_radius_mm", s.sphereRadiusMm},
          {"skin_clearance_mm", s.skinClearanceMm},
          {"theta2_min_formula_deg", s.theta2MinFormulaDeg},
          {"theta2_max_formula_deg", s.theta2MaxFormulaDeg},
          {"theta2_min_contact_deg", optionalJson(s.theta2MinContactDeg)},
          {"theta2_max_contact_deg", optionalJson(s.theta2MaxContactDeg)},
          {"min_contact", s.minContactPair},
          {"max_contact", s.maxContactPair},
          {"method", s.method}};
}

}  // namespace

std::string gateToJson(const GateReport& gate) { return gateJson(gate).dump(1) + "\n"; }

std::string partsToJson(const PartsManifest& m) {
  json parts = json::array();
  bool allPassed = m.failures.empty();
  for (const PartRecord& p : m.parts) {
    allPassed = allPassed && p.gate.passed() && (!p.fit || p.fit->passed);
    parts.push_back({{"name", p.name},
                     {"role", p.role},
                     {"file", p.file.empty() ? json(nullptr) : json(p.file)},
                     {"step_file", p.stepFile.empty() ? json(nullptr) : json(p.stepFile)},
                     {"volume_cm3", p.volumeCm3},
                     {"mass_g", p.massG},
                     {"bounding_box_mm", boxJson(p.gate.boundsMm)},
                     {"min_wall_mm", optionalJson(p.gate.minWallMm)},
                     {"gate", gateJson(p.gate)},
                     {"fit", fitJson(p.fit)},
                     {"bores", boresJson(p.bores)},
                     {"notes", p.notes}});
  }
  json doc = {
      {"schema", "exofit.parts"},
      {"schema_version", kPartsSchemaVersion},
      {"units", {{"length", "mm"}, {"angle", "deg"}, {"volume", "cm3"}, {"mass", "g"}}},
      {"subject_id", m.subjectId},
      {"side", std::string(sideName(m.side))},
      {"shoulder", m.shoulder},
      {"material", {{"name", m.material.name}, {"density_g_per_cm3", m.material.densityGPerCm3}}},
      {"options",
       {{"clearance_mm", m.clearanceMm},
        {"thickness_mm", m.thicknessMm},
        {"voxel_mm", m.voxelMm},
        {"printer_resolution_mm", m.printerResolutionMm}}},
      {"skin",
       {{"method", m.skinMethod},
        {"deviation_p95_mm", m.skinDeviationP95Mm},
        {"deviation_max_mm", m.skinDeviationMaxMm}}},
      {"scissors", m.scissors ? scissorsJson(*m.scissors) : json(nullptr)},
      {"parts", parts},
      {"failures", m.failures},
      {"passed", allPassed}};
  return doc.dump(1) + "\n";
}

Status writePartsJson(const std::filesystem::path& path, const PartsManifest& manifest) {
  return writeFileAtomically(path, partsToJson(manifest));
}

}  // namespace exofit::io
