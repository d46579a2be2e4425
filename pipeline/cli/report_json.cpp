// SPDX-License-Identifier: GPL-3.0-or-later
#include "report_json.h"

#include <fmt/format.h>

#include "kinematics_json.h"

namespace exofit::cli {

nlohmann::json boundingBoxJson(const Vertices& points) {
  const Eigen::AlignedBox3d box = boundingBox(points);
  if (box.isEmpty()) return nullptr;
  return {{"min", vec3Json(box.min())},
          {"max", vec3Json(box.max())},
          {"size", vec3Json(box.sizes())}};
}

nlohmann::json validationJson(const ValidationReport& r) {
  nlohmann::json loops = nlohmann::json::array();
  for (const BoundaryLoop& l : r.boundaryLoops)
    loops.push_back({{"edges", l.edgeCount}, {"length_mm", l.lengthMm}});
  return {
      {"vertices", r.vertexCount},
      {"faces", r.faceCount},
      {"non_finite_vertices", r.nonFiniteVertices},
      {"out_of_range_faces", r.outOfRangeFaces},
      {"degenerate_faces", r.degenerateFaces},
      {"duplicate_faces", r.duplicateFaces},
      {"unreferenced_vertices", r.unreferencedVertices},
      {"edges", r.edgeCount},
      {"boundary_edges", r.boundaryEdges},
      {"non_manifold_edges", r.nonManifoldEdges},
      {"non_manifold_vertices", r.nonManifoldVertices},
      {"inconsistent_edges", r.inconsistentEdges},
      {"orientation_consistent", r.orientationConsistent},
      {"boundary_loops", loops},
      {"components", r.components},
      {"euler_characteristic", r.eulerCharacteristic},
      {"closed", r.closed},
      {"surface_area_mm2", r.surfaceAreaMm2},
      {"volume_mm3", r.volumeMm3 ? nlohmann::json(*r.volumeMm3) : nlohmann::json(nullptr)},
  };
}

std::string validationText(const ValidationReport& r) {
  std::string out;
  auto line = [&](bool defect, const std::string& text) {
    out += fmt::format("  {} {}\n", defect ? "!" : " ", text);
  };
  line(false,
       fmt::format("{} vertices, {} faces, {} edges", r.vertexCount, r.faceCount, r.edgeCount));
  line(r.nonFiniteVertices > 0, fmt::format("non-finite vertices: {}", r.nonFiniteVertices));
  line(r.outOfRangeFaces > 0,
       fmt::format("faces with out-of-range indices: {}", r.outOfRangeFaces));
  line(r.degenerateFaces > 0, fmt::format("degenerate faces: {}", r.degenerateFaces));
  line(r.duplicateFaces > 0, fmt::format("duplicate faces: {}", r.duplicateFaces));
  line(r.unreferencedVertices > 0,
       fmt::format("unreferenced vertices: {}", r.unreferencedVertices));
  line(r.nonManifoldEdges > 0, fmt::format("non-manifold edges: {}", r.nonManifoldEdges));
  line(r.nonManifoldVertices > 0, fmt::format("non-manifold vertices: {}", r.nonManifoldVertices));
  line(!r.orientationConsistent,
       fmt::format("orientation: {}", r.orientationConsistent ? std::string("consistent")
                                                              : fmt::format("{} edges inconsistent",
                                                                            r.inconsistentEdges)));
  std::string loops = fmt::format("boundary loops (holes): {}", r.boundaryLoops.size());
  for (size_t i = 0; i < r.boundaryLoops.size() && i < 5; ++i)
    loops += fmt::format("{} {:.1f} mm", i == 0 ? ":" : ",", r.boundaryLoops[i].lengthMm);
  if (r.boundaryLoops.size() > 5) loops += ", …";
  line(!r.boundaryLoops.empty(), loops);
  line(r.components != 1, fmt::format("connected components: {}", r.components));
  line(!r.closed, fmt::format("closed: {}", r.closed ? "yes" : "no"));
  line(false, fmt::format("surface area: {:.1f} mm²", r.surfaceAreaMm2));
  if (r.volumeMm3) line(false, fmt::format("volume: {:.1f} mm³", *r.volumeMm3));
  return out;
}

}  // namespace exofit::cli
