// SPDX-License-Identifier: GPL-3.0-or-later
#include "kinematics_json.h"

namespace exofit::cli {

using nlohmann::json;

json vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json jointAnglesJson(const JointAngles& anglesRad) {
  json out = json::object();
  for (int i = 0; i < kJointCount; ++i) out[std::string(jointName(i))] = degrees(anglesRad[i]);
  return out;
}

json jointRangesJson(const JointRanges& ranges) {
  json out = json::object();
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = ranges[static_cast<size_t>(i)];
    out[std::string(jointName(i))] = {{"min", degrees(r.minRad)}, {"max", degrees(r.maxRad)}};
  }
  return out;
}

json qualityFlagsJson(const std::vector<QualityFlag>& flags) {
  json out = json::array();
  for (const QualityFlag& f : flags)
    out.push_back({{"code", f.code},
                   {"severity", std::string(severityName(f.severity))},
                   {"message", f.message}});
  return out;
}

json parametersSummaryJson(const SubjectParameters& p) {
  const SubjectDimensions& d = p.dimensions;
  const ChainDimensions& c = p.chain;
  return {
      {"subject_id", p.subjectId},
      {"side", std::string(sideName(p.side))},
      {"dimensions_mm",
       {{"d1", d.d1Mm}, {"d2", d.d2Mm}, {"d3", d.d3Mm}, {"d4", d.d4Mm}, {"t", d.tMm}}},
      {"chain_mm",
       {{"x1", c.x1Mm},
        {"y1", c.y1Mm},
        {"z1", c.z1Mm},
        {"c1", c.c1Mm},
        {"c2", c.c2Mm},
        {"h1", c.h1Mm},
        {"h2", c.h2Mm},
        {"b1", c.b1Mm},
        {"b2", c.b2Mm},
        {"t", c.tMm},
        {"e1", c.e1Mm},
        {"a1", c.a1Mm},
        {"a2", c.a2Mm},
        {"m", c.mMm}}},
      {"ring_inner_radius_mm", p.ringInnerRadiusMm},
      {"rest_angles_deg", jointAnglesJson(p.restAnglesRad)},
      {"joint_ranges_deg", jointRangesJson(p.jointRanges)},
      {"no_clavicle_angle_deg", degrees(p.noClavicleAngleRad)},
      {"quality_flags", qualityFlagsJson(p.qualityFlags)},
  };
}

json ssmAnalysisJson(const kinematics::SsmAnalysis& a) {
  const auto& l = a.limits;
  json samples = json::array();
  for (const auto& s : a.samples)
    samples.push_back({{"theta2_deg", degrees(s.theta2Rad)},
                       {"phi2_deg", degrees(s.phi2Rad)},
                       {"manipulability_zxz", s.manipulabilityZxz},
                       {"manipulability_links", s.manipulabilityLinks}});
  json singular = json::array();
  for (const auto& s : a.singularities)
    singular.push_back({{"name", s.name},
                        {"theta2_deg", degrees(s.theta2Rad)},
                        {"phi2_deg", s.phi2Rad ? json(degrees(*s.phi2Rad)) : json(nullptr)},
                        {"within_limits", s.withinLimits},
                        {"margin_deg", degrees(s.marginRad)},
                        {"description", s.description}});
  json links = json::array();
  for (const auto& k : a.links) {
    json joints = json::array();
    for (double j : k.jointsAtRad) joints.push_back(degrees(j));
    links.push_back({{"name", k.name},
                     {"arc_deg", degrees(k.arcRad)},
                     {"arc_length_mm", k.arcRad * a.design.sphereRadiusMm},
                     {"joints_at_deg", joints},
                     {"layer", k.layer}});
  }
  const double minZxz =
      std::min(a.samples.front().manipulabilityZxz, a.samples.back().manipulabilityZxz);
  return {
      {"design",
       {{"alpha_deg", degrees(a.design.alphaRad)},
        {"beta_deg", degrees(a.design.betaRad)},
        {"rhombi", a.design.rhombi},
        {"sphere_radius_mm", a.design.sphereRadiusMm}}},
      {"theta2_min_deg", degrees(l.theta2MinRad)},
      {"theta2_max_deg", degrees(l.theta2MaxRad)},
      {"theta2_prime_deg", degrees(l.theta2PrimeRad)},
      {"theta2_stretched_deg", degrees(l.theta2StretchedRad)},
      {"phi2_at_theta2_min_deg", degrees(l.phi2AtMinRad)},
      {"phi2_at_theta2_max_deg", degrees(l.phi2AtMaxRad)},
      {"neutral_theta2_deg", 90.0},
      {"external_rotation_deg", degrees(a.externalRotationRad)},
      {"internal_rotation_deg", degrees(a.internalRotationRad)},
      {"neutral_within_range", a.externalRotationRad >= 0.0 && a.internalRotationRad >= 0.0},
      {"manipulability",
       {{"samples", samples},
        {"min_zxz", minZxz},
        {"min_links", a.leastManipulable.manipulabilityLinks},
        {"min_links_at_theta2_deg", degrees(a.leastManipulable.theta2Rad)}}},
      {"singularities", singular},
      {"links", links},
  };
}

}  // namespace exofit::cli
