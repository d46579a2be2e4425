// SPDX-License-Identifier: GPL-3.0-or-later
#include "part_output.h"

#include <fmt/format.h>

namespace exofit::cli {

namespace fs = std::filesystem;

nlohmann::json partSetJson(const fs::path& dir, const PartsManifest& m) {
  nlohmann::json parts = nlohmann::json::array();
  for (const PartRecord& p : m.parts) {
    const GateCheck* failure = p.gate.firstFailure();
    parts.push_back(
        {{"name", p.name},
         {"role", p.role},
         {"file", p.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.file)},
         {"gate_passed", p.gate.passed()},
         {"gate_failure", failure
                              ? nlohmann::json(std::string(gateCriterionName(failure->criterion)) +
                                               ": " + failure->detail)
                              : nlohmann::json(nullptr)},
         {"volume_cm3", p.volumeCm3},
         {"mass_g", p.massG},
         {"min_wall_mm", p.gate.minWallMm ? nlohmann::json(*p.gate.minWallMm) : nlohmann::json()},
         {"fit", p.fit
                     ? nlohmann::json{{"passed", p.fit->passed},
                                      {"mean_mm", p.fit->meanMm},
                                      {"p5_mm", p.fit->p5Mm},
                                      {"p95_mm", p.fit->p95Mm},
                                      {"fraction_within_tolerance", p.fit->fractionWithinTolerance}}
                     : nlohmann::json(nullptr)}});
  }
  return {{"status", allPartsPassed(m) ? "ok" : "failed"},
          {"out", dir.string()},
          {"parts_json", (dir / "parts.json").string()},
          {"assembly", (dir / "assembly.3mf").string()},
          {"skin",
           {{"method", m.skinMethod},
            {"deviation_p95_mm", m.skinDeviationP95Mm},
            {"deviation_max_mm", m.skinDeviationMaxMm}}},
          {"parts", parts},
          {"failures", m.failures}};
}

std::string partSetText(const fs::path& dir, const PartsManifest& m) {
  std::string out;
  if (!m.skinMethod.empty())
    out += fmt::format("skin: {} (scan within {:.2f} mm p95, {:.2f} mm max)\n", m.skinMethod,
                       m.skinDeviationP95Mm, m.skinDeviationMaxMm);
  if (m.scissors) {
    const ScissorsReport& s = *m.scissors;
    out += fmt::format(
        "scissors: n {}, α {:.1f}°, β {:.1f}°, sphere radius {:.0f} mm (skin clearance {:.1f} mm); "
        "θ2 contacts {} … {} ° vs formulas {:.2f} … {:.2f}°\n",
        s.rhombi, s.alphaDeg, s.betaDeg, s.sphereRadiusMm, s.skinClearanceMm,
        s.theta2MinContactDeg ? fmt::format("{:.2f}", *s.theta2MinContactDeg) : "none",
        s.theta2MaxContactDeg ? fmt::format("{:.2f}", *s.theta2MaxContactDeg) : "none",
        s.theta2MinFormulaDeg, s.theta2MaxFormulaDeg);
  }
  for (const PartRecord& p : m.parts) {
    std::string fit = "—";
    if (p.fit)
      fit = fmt::format("gap mean {:.2f}, p5 {:.2f}, p95 {:.2f} mm, {:.0f} % within ±{:.1f}",
                        p.fit->meanMm, p.fit->p5Mm, p.fit->p95Mm,
                        100.0 * p.fit->fractionWithinTolerance, p.fit->toleranceMm);
    out +=
        fmt::format("  {:<18} {:<6} {:7.1f} cm³ {:7.1f} g  wall {:5.2f} mm  {}{}\n", p.name,
                    p.gate.passed() ? "ok" : "FAILED", p.volumeCm3, p.massG,
                    p.gate.minWallMm.value_or(0.0), fit, p.file.empty() ? "  (not written)" : "");
  }
  for (const std::string& f : m.failures) out += fmt::format("  failed: {}\n", f);
  out += fmt::format("wrote {} (parts/, assembly.3mf, parts.json)\n", dir.string());
  return out;
}

}  // namespace exofit::cli
