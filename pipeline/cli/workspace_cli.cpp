// SPDX-License-Identifier: GPL-3.0-or-later
#include "workspace_cli.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "exofit/io/point_cloud_io.h"

namespace exofit::cli {

Result<std::optional<double>> parseAlphaRadius(const std::string& text) {
  if (text == "auto") return std::optional<double>{};
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) ||
      value <= 0.0)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("--alpha takes a positive radius in mm or 'auto', got '{}'", text));
  return std::optional<double>{value};
}

Result<Vertices> readCloudPoints(const std::string& path, const std::string& units) {
  io::CloudReadOptions read;
  if (units == "auto") {
    read.units = std::nullopt;
  } else {
    read.units = parseUnit(units);
    if (!read.units)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--units takes mm, cm, dm, m or auto, got '{}'", units));
  }
  Result<io::LoadedCloud> cloud = io::readPointCloud(path, read);
  if (!cloud) return std::unexpected(cloud.error());
  return std::move(cloud->cloud.points);
}

nlohmann::json hullJson(const workspace::Hull& h) {
  const workspace::HullTopology& t = h.topology;
  return {{"volume_m3", h.volumeMm3 * 1e-9},
          {"alpha_radius_mm", h.alphaRadiusMm},
          {"points", h.inputPoints},
          {"method", std::string(workspace::hullMethodName(h.method))},
          {"radius_automatic", h.radiusAutomatic},
          {"radius_failing_below_mm",
           h.radiusAutomatic ? nlohmann::json(h.radiusBracketLowMm) : nlohmann::json(nullptr)},
          {"radius_evaluations", h.radiusEvaluations},
          {"convex_hull_m3", h.convexHullVolumeMm3 * 1e-9},
          {"distinct_points", h.distinctPoints},
          {"points_outside", h.pointsOutside},
          {"cells", h.cells},
          {"kept_cells", h.keptCells},
          {"boundary",
           {{"faces", t.faces},
            {"vertices", t.vertices},
            {"components", t.components},
            {"open_edges", t.openEdges},
            {"non_manifold_edges", t.nonManifoldEdges},
            {"non_manifold_vertices", t.nonManifoldVertices},
            {"euler_characteristic", t.eulerCharacteristic},
            {"closed", t.closed()},
            {"manifold", t.manifold()}}},
          {"warnings", h.warnings}};
}

std::string hullText(const workspace::Hull& h) {
  const workspace::HullTopology& t = h.topology;
  return fmt::format(
      "volume {:.4f} m³ ({} method, R = {:.2f} mm{}; convex hull {:.4f} m³)\n"
      "  {} points ({} distinct, {} left outside the hull), {} of {} tetrahedra kept\n"
      "  boundary: {} faces, {}, {}, {} piece{}, Euler characteristic {}\n",
      h.volumeMm3 * 1e-9, workspace::hullMethodName(h.method), h.alphaRadiusMm,
      h.radiusAutomatic ? fmt::format(", automatic: {:.2f} mm fails", h.radiusBracketLowMm)
                        : std::string(", given"),
      h.convexHullVolumeMm3 * 1e-9, h.inputPoints, h.distinctPoints, h.pointsOutside, h.keptCells,
      h.cells, t.faces, t.closed() ? "closed" : "open", t.manifold() ? "manifold" : "not manifold",
      t.components, t.components == 1 ? "" : "s", t.eulerCharacteristic);
}

}  // namespace exofit::cli
