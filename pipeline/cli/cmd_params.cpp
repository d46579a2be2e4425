// SPDX-License-Identifier: GPL-3.0-or-later
// exofit params INPUT.json --out PARAMS.json: the per-user parameters of spec §3.1 from a
// subject's landmarks (a LANDMARKS.json of exofit landmarks, or a ground-truth file) and a
// device configuration.
#include <fmt/format.h>

#include <filesystem>
#include <functional>
#include <map>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/device_json.h"
#include "exofit/io/document_schema.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/params_json.h"
#include "exofit/io/truth_json.h"
#include "exofit/kinematics/parameter_derivation.h"
#include "exofit/pipeline/version.h"
#include "kinematics_json.h"

namespace exofit::cli {

namespace {

struct ParamsOptions {
  std::string input;
  std::string device;
  std::string out;
  CommonOptions common;
};

using InputLoader =
    std::function<Result<ParameterInputs>(const std::string& path, const DeviceConfig& device)>;

Result<ParameterInputs> inputsFromTruthFile(const std::string& path, const DeviceConfig&) {
  auto truth = io::readTruth(path);
  if (!truth) return std::unexpected(truth.error());
  auto inputs = parameterInputsFromTruth(*truth);
  if (!inputs) return std::unexpected(withContext(inputs.error(), path));
  return inputs;
}

// A LANDMARKS.json from exofit landmarks; t is taken at the device's A3 ring position.
Result<ParameterInputs> inputsFromLandmarksFile(const std::string& path,
                                                const DeviceConfig& device) {
  auto doc = io::readLandmarks(path);
  if (!doc) return std::unexpected(doc.error());
  auto inputs =
      parameterInputsFromLandmarks(doc->result, doc->scanSha256, device.ringPositionFraction);
  if (!inputs) return std::unexpected(withContext(inputs.error(), path));
  inputs->subjectId = std::filesystem::path(doc->scanFile).stem().string();
  return inputs;
}

// Every document kind `exofit params` accepts, by its "schema" string.
const std::map<std::string, InputLoader>& inputLoaders() {
  static const std::map<std::string, InputLoader> loaders{
      {"exofit.truth", &inputsFromTruthFile}, {"exofit.landmarks", &inputsFromLandmarksFile}};
  return loaders;
}

Result<ParameterInputs> loadInputs(const std::string& path, const DeviceConfig& device) {
  auto schema = io::readDocumentSchema(path);
  if (!schema) return std::unexpected(schema.error());
  const auto& loaders = inputLoaders();
  const auto loader = loaders.find(*schema);
  if (loader == loaders.end()) {
    std::string known;
    for (const auto& [name, fn] : loaders) known += (known.empty() ? "" : ", ") + name;
    return fail(ErrorCode::UnsupportedFormat,
                fmt::format("{}: a '{}' document; exofit params reads {}", path, *schema, known));
  }
  return loader->second(path, device);
}

void printSummary(const SubjectParameters& p, const std::string& out) {
  const SubjectDimensions& d = p.dimensions;
  const ChainDimensions& c = p.chain;
  fmt::print("{} ({} arm) -> {}\n", p.subjectId.empty() ? "subject" : p.subjectId, sideName(p.side),
             out);
  fmt::print("  d1 {:.2f}  d2 {:.2f}  d3 {:.2f}  d4 {:.2f}  t {:.2f} mm\n", d.d1Mm, d.d2Mm, d.d3Mm,
             d.d4Mm, d.tMm);
  fmt::print(
      "  Table 1 (mm): x1 {:.2f} y1 {:.2f} z1 {:.2f} c1 {:.2f} c2 {:.2f} h1 {:.2f} h2 {:.2f}\n"
      "                b1 {:.2f} b2 {:.2f} t {:.2f} e1 {:.2f} a1 {:.2f} a2 {:.2f} m {:.2f}\n",
      c.x1Mm, c.y1Mm, c.z1Mm, c.c1Mm, c.c2Mm, c.h1Mm, c.h2Mm, c.b1Mm, c.b2Mm, c.tMm, c.e1Mm, c.a1Mm,
      c.a2Mm, c.mMm);
  fmt::print("  ring inner radius {:.2f} mm\n", p.ringInnerRadiusMm);
  fmt::print("  rest angles (deg): ");
  for (int i = 0; i < kJointCount; ++i)
    fmt::print("{}{} {:.2f}", i ? ", " : "", jointName(i), degrees(p.restAnglesRad[i]));
  fmt::print("\n  joint ranges (deg): ");
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = p.jointRanges[static_cast<size_t>(i)];
    fmt::print("{}{} {:.1f}…{:.1f}", i ? ", " : "", jointName(i), degrees(r.minRad),
               degrees(r.maxRad));
  }
  fmt::print("\n");
  for (const QualityFlag& f : p.qualityFlags)
    fmt::print("  {} {}: {}\n", f.severity == FlagSeverity::Warning ? "!" : " ", f.code, f.message);
}

int runParams(const ParamsOptions& o) {
  for (const std::string* other : {&o.input, &o.device}) {
    if (other->empty()) continue;
    if (auto s = refuseToOverwriteInput(*other, o.out); !s) return reportError(s.error(), o.common);
  }
  DeviceConfig device;
  if (!o.device.empty()) {
    auto read = io::readDeviceConfig(o.device);
    if (!read) return reportError(read.error(), o.common);
    device = *read;
  }
  auto inputs = loadInputs(o.input, device);
  if (!inputs) return reportError(inputs.error(), o.common);
  auto params = kinematics::computeSubjectParameters(*inputs, device);
  if (!params) return reportError(withContext(params.error(), o.input), o.common);
  params->exofitVersion = std::string(pipeline::kVersion);
  params->inputFile = o.input;
  if (auto s = io::writeParams(o.out, *params); !s) return reportError(s.error(), o.common);
  if (o.common.json) {
    nlohmann::json doc = parametersSummaryJson(*params);
    doc["status"] = "ok";
    doc["output"] = o.out;
    printJson(doc);
  } else {
    printSummary(*params, o.out);
  }
  return kExitOk;
}

}  // namespace

void addParamsCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "params", "Derive the per-user parameters ([PM18] Tables 1-3) from a subject's landmarks");
  cmd->footer(
      "Input: a LANDMARKS.json written by exofit landmarks (joint centres, axes, body frame,\n"
      "the back plate where A1 leaves the back and the upper-arm half-thickness t, taken at the\n"
      "device's A3 ring position), or a ground-truth file (exofit.truth: joint centres\n"
      "SC/GH/elbow/wrist, axes A1-A5, points_mm.back_plate, t). The device file (DEVICE.json, "
      "every field optional) sets the design\n"
      "offsets y1 c2 h1 e1 a1 a2, the A3 ring (position along the arm, clearance), joint ranges\n"
      "and the scissors mechanism; without it the papers' values are used (docs/kinematics.md).\n"
      "Output: params.json (docs/params.schema.json): d1-d4 and t, every Table 1 length, the\n"
      "rest angles of the scan pose, absolute joint ranges and quality flags. Lengths mm, angles\n"
      "degrees. Geometry that breaks a rule of the method is flagged (!), not refused.\n"
      "Exit codes: 0 ok, 2 bad usage, 3 bad input, 4 could not write.\n"
      "Example: exofit params scan.landmarks.json --device DEVICE.json --out params.json");
  cmd->add_option("input", o->input, "LANDMARKS.json (exofit landmarks) or truth JSON file")
      ->required();
  cmd->add_option("--device", o->device,
                  "Device configuration DEVICE.json (default: papers' values)");
  cmd->add_option("--out", o->out, "params.json to write (atomically)")->required();
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runParams(*o); }; });
}

}  // namespace exofit::cli
