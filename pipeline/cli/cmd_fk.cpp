// SPDX-License-Identifier: GPL-3.0-or-later
// exofit fk: the tracked wrist point of the exoskeleton at given joint angles ([PM18] eqs. 4–11).
#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/params_json.h"
#include "exofit/kinematics/forward_kinematics.h"
#include "exofit/kinematics/parameter_derivation.h"
#include "kinematics_json.h"

namespace exofit::cli {

namespace {

struct FkOptions {
  std::string params;
  bool table2 = false;
  std::string variant = "coronal";
  std::string angles;
  bool frames = false;
  CommonOptions common;
};

// "G1,G2,G3,G4,G5" in degrees (kept as given for the report).
Result<JointAngles> parseAnglesDeg(const std::string& text) {
  std::vector<std::string> items(1);
  for (char c : text) {
    if (c == ',')
      items.emplace_back();
    else if (c != ' ')
      items.back() += c;
  }
  if (items.size() != kJointCount)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("--angles needs five comma-separated angles in degrees (γ1 sc, γ2 "
                            "abduction, γ3 flexion, γ4 humeral rotation, γ5 elbow); got {} in '{}'",
                            items.size(), text));
  JointAngles q;
  for (int i = 0; i < kJointCount; ++i) {
    const std::string& item = items[static_cast<size_t>(i)];
    double value = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() ||
        !std::isfinite(value))
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--angles: '{}' ({}) is not a number of degrees, e.g. "
                              "--angles 0,30,10,-20,90",
                              item, jointName(i)));
    q[i] = value;
  }
  return q;
}

// {"sc": …, "abduction": …} of angles already in degrees.
nlohmann::json degreesJson(const JointAngles& anglesDeg) {
  nlohmann::json out = nlohmann::json::object();
  for (int i = 0; i < kJointCount; ++i) out[std::string(jointName(i))] = anglesDeg[i];
  return out;
}

struct LoadedModel {
  kinematics::ExoskeletonModel model;
  std::optional<SubjectParameters> params;  // set with --params
};

Result<LoadedModel> loadModel(const FkOptions& o, kinematics::Variant variant) {
  if (o.table2) return LoadedModel{kinematics::table2Model(variant), std::nullopt};
  auto params = io::readParams(o.params);
  if (!params) return std::unexpected(params.error());
  auto model = kinematics::modelFromParameters(*params, variant);
  if (!model) return std::unexpected(withContext(model.error(), o.params));
  return LoadedModel{*model, *params};
}

nlohmann::json framesJson(const kinematics::ExoskeletonModel& model, const JointAngles& q) {
  nlohmann::json out = nlohmann::json::array();
  const auto frames = kinematics::chainFrames(model, q);
  for (std::size_t i = 0; i < frames.size(); ++i)
    out.push_back({{"frame", i + 1},
                   {"origin_mm", vec3Json(frames[i].topRightCorner<3, 1>())},
                   {"z_axis", vec3Json(frames[i].block<3, 1>(0, 2))}});
  return out;
}

int runFk(const FkOptions& o) {
  const auto variant = kinematics::parseVariant(o.variant);
  if (!variant)  // CLI11 checks the set; this guards the parse
    return reportError(
        {ErrorCode::InvalidArgument, "--variant must be coronal, none or transverse"}, o.common);
  auto anglesDeg = parseAnglesDeg(o.angles);
  if (!anglesDeg) return reportError(anglesDeg.error(), o.common);
  const JointAngles given = anglesDeg->unaryExpr([](double a) { return radians(a); });
  auto loaded = loadModel(o, *variant);
  if (!loaded) return reportError(loaded.error(), o.common);
  const kinematics::ExoskeletonModel& model = loaded->model;
  const JointAngles q = kinematics::effectiveAngles(model, given);
  JointAngles usedDeg = *anglesDeg;
  if (q[0] != given[0]) {
    usedDeg[0] = degrees(q[0]);
    logWarning(
        fmt::format("the no-clavicle variant holds γ1 at {:.4g}°; the given {:.4g}° is "
                    "not used",
                    usedDeg[0], (*anglesDeg)[0]));
  }
  const Eigen::Vector3d point = kinematics::trackedPoint(model, q);
  const double chainCheck = (kinematics::trackedPointByChain(model, q) - point).norm();
  std::vector<std::string> outside;
  for (int i = 0; i < kJointCount; ++i) {
    if (i == 0 && *variant == kinematics::Variant::NoClavicle) continue;
    if (!model.jointRanges()[static_cast<size_t>(i)].contains(q[i]))
      outside.emplace_back(jointName(i));
  }
  if (!outside.empty())
    logWarning(fmt::format("outside the device's joint range: {} (the point is still computed)",
                           fmt::join(outside, ", ")));

  if (o.common.json) {
    nlohmann::json doc = {{"status", "ok"},
                          {"point_mm", vec3Json(point)},
                          {"frame", "kinematic_base"},
                          {"variant", std::string(kinematics::variantName(*variant))},
                          {"dimensions", o.table2 ? "table2" : o.params},
                          {"angles_deg", degreesJson(usedDeg)},
                          {"within_ranges", outside.empty()},
                          {"outside_ranges", outside},
                          {"chain_check_mm", chainCheck}};
    if (loaded->params)
      doc["point_body_mm"] = vec3Json(toBodyFrame(loaded->params->baseFrame, point));
    if (o.frames) doc["frames"] = framesJson(model, q);
    printJson(doc);
    return kExitOk;
  }
  fmt::print("P = ({:.4f}, {:.4f}, {:.4f}) mm  [kinematic base frame, {} variant, {}]\n", point.x(),
             point.y(), point.z(), kinematics::variantName(*variant),
             o.table2 ? "Table 2 dimensions" : o.params);
  if (loaded->params) {
    const Eigen::Vector3d body = toBodyFrame(loaded->params->baseFrame, point);
    fmt::print("  body frame: ({:.4f}, {:.4f}, {:.4f}) mm\n", body.x(), body.y(), body.z());
  }
  fmt::print("  4×4 chain agrees to {:.2g} mm\n", chainCheck);
  if (o.frames) {
    const auto frames = kinematics::chainFrames(model, q);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Eigen::Vector3d origin = frames[i].topRightCorner<3, 1>();
      const Eigen::Vector3d axis = frames[i].block<3, 1>(0, 2);
      fmt::print(
          "  frame {}: origin ({:.3f}, {:.3f}, {:.3f}) mm, z axis ({:.4f}, {:.4f}, {:.4f})\n",
          i + 1, origin.x(), origin.y(), origin.z(), axis.x() + 0.0, axis.y() + 0.0,
          axis.z() + 0.0);
    }
  }
  return kExitOk;
}

}  // namespace

void addFkCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<FkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "fk", "Forward kinematics: the exoskeleton's tracked wrist point at given joint angles");
  cmd->footer(
      "Angles are the chain angles of [PM18] Table 1 in degrees, in this order:\n"
      "  γ1 clavicle (SC), γ2 abduction, γ3 flexion, γ4 humeral rotation, γ5 elbow flexion;\n"
      "0,0,0,0,90 is the arm hanging with the forearm pointing forward.\n"
      "The point is in mm in the kinematic base frame: origin on the back plate, x lateral\n"
      "toward the scanned arm, y anterior, z up (with --params also in the body frame).\n"
      "Variants: coronal (clavicle in the coronal plane, the proposed design), none (γ1 fixed:\n"
      "at the subject's rest angle with --params, 0 with --table2), transverse (clavicle\n"
      "turning about the vertical axis, [PM18] Table 5).\n"
      "Example: exofit fk --table2 --variant coronal --angles 15,15,15,15,105 --json\n"
      "         -> {\"point_mm\": [196.4493, 297.6887, -106.9192], ...}");
  auto* source = cmd->add_option_group("dimensions", "Where the dimensions come from");
  source->add_option("--params", o->params, "params.json of a subject (from 'exofit params')");
  source->add_flag("--table2", o->table2, "The paper's CAD prototype ([PM18] Table 2)");
  source->require_option(1);
  cmd->add_option("--variant", o->variant, "Shoulder design")
      ->check(CLI::IsMember({"coronal", "none", "transverse"}))
      ->default_str("coronal");
  cmd->add_option("--angles", o->angles, "γ1,γ2,γ3,γ4,γ5 in degrees, comma-separated")
      ->required()
      ->allow_extra_args(false);
  cmd->add_flag("--frames", o->frames, "Also print every frame's origin and z axis (frames 1-5: the joint axes)");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runFk(*o); }; });
}

}  // namespace exofit::cli
