// SPDX-License-Identifier: GPL-3.0-or-later
// exofit mannequin: a parametric virtual subject (mesh + ground truth) in the scan posture.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <system_error>

#include "cli_support.h"
#include "commands.h"
#include "exofit/core/atomic_file.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "exofit/mannequin/mannequin.h"
#include "exofit/pipeline/version.h"

namespace exofit::cli {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct MannequinCliOptions {
  std::string preset = "male_p50";
  std::vector<std::string> sets;
  std::string pose = "35,90,10";
  std::string side = "right";
  double resolutionMm = 1.0;
  std::optional<std::uint64_t> seed;
  std::string out, truth;
  CommonOptions common;
};

Result<mannequin::MannequinPose> parseMannequinPose(const std::string& text) {
  double v[3];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("--pose '{}': give three angles in degrees, ABDUCTION,FLEXION,ROTATION "
                            "(e.g. --pose 35,90,10)",
                            text));
  return mannequin::MannequinPose{v[0] * kDeg, v[1] * kDeg, v[2] * kDeg};
}

// Applies the preset and every --set key=value; returns the keys set by hand.
Result<std::vector<std::string>> applyMeasurements(const MannequinCliOptions& o,
                                                   mannequin::Anthropometry& body) {
  auto preset = mannequin::presetAnthropometry(o.preset);
  if (!preset) return std::unexpected(preset.error());
  body = *preset;
  std::vector<std::string> keys;
  for (const std::string& s : o.sets) {
    const size_t eq = s.find('=');
    double value = NAN;
    size_t used = 0;
    if (eq != std::string::npos) {
      try {
        value = std::stod(s.substr(eq + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
    }
    if (eq == std::string::npos || used == 0 || used != s.size() - eq - 1)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--set '{}': write KEY=VALUE with the value in mm, e.g. --set "
                              "upper_arm_length=300",
                              s));
    const std::string key = s.substr(0, eq);
    if (auto ok = mannequin::setParameter(body, key, value); !ok)
      return std::unexpected(ok.error());
    keys.push_back(key);
  }
  return keys;
}

std::string commandLine(const MannequinCliOptions& o) {
  std::string c = fmt::format("exofit mannequin --preset {} --pose {} --side {} --resolution {}",
                              o.preset, o.pose, o.side, o.resolutionMm);
  if (o.seed) c += fmt::format(" --seed {}", *o.seed);
  for (const std::string& s : o.sets) c += " --set " + s;
  return c + fmt::format(" --out {} --truth {}", o.out, o.truth);
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Writes the mesh beside its target, then the truth, then renames the mesh into place, so a
// failure leaves neither file half-written and no mesh without its truth.
Status writeOutputs(const MannequinCliOptions& o, const mannequin::Mannequin& m) {
  const std::filesystem::path out(o.out);
  const std::filesystem::path staged =
      out.parent_path() /
      ("." + out.filename().string() + ".exofit-partial" + out.extension().string());
  if (auto ok = io::writeMesh(staged, m.mesh); !ok) return ok;
  if (auto ok = io::writeTruth(o.truth, m.truth); !ok) {
    std::error_code ignored;
    std::filesystem::remove(staged, ignored);
    return ok;
  }
  std::error_code ec;
  std::filesystem::rename(staged, out, ec);
  if (ec) {
    std::filesystem::remove(staged, ec);
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot move the mesh into place: {}", o.out, ec.message()));
  }
  return {};
}

int runMannequin(const MannequinCliOptions& o) {
  mannequin::MannequinOptions options;
  auto keys = applyMeasurements(o, options.body);
  if (!keys) return reportError(keys.error(), o.common);
  options.fixedKeys = *keys;
  auto pose = parseMannequinPose(o.pose);
  if (!pose) return reportError(pose.error(), o.common);
  options.pose = *pose;
  options.side = parseSide(o.side).value_or(Side::Right);
  options.resolutionMm = o.resolutionMm;
  options.seed = o.seed;
  options.subjectId = fmt::format("{}_{}{}", o.preset, o.side,
                                  o.seed ? fmt::format("_seed{}", *o.seed) : std::string());
  options.provenance["generator"] = fmt::format("exofit mannequin {}", pipeline::kVersion);
  options.provenance["command"] = commandLine(o);
  options.provenance["exofit_version"] = std::string(pipeline::kVersion);
  options.provenance["preset"] = o.preset;
  if (const auto ok = io::meshFormatFromPath(o.out); !ok)
    return reportError(
        Error{ErrorCode::InvalidArgument,
              fmt::format("--out {}: unknown mesh format; use .ply, .stl, .obj, .off or .3mf",
                          o.out)},
        o.common);
  if (sameFile(o.out, o.truth) || o.out == o.truth)
    return reportError(Error{ErrorCode::InvalidArgument,
                             "--out and --truth name the same file; give two different paths"},
                       o.common);
  if (auto ok = mannequin::checkOptions(options); !ok) return reportError(ok.error(), o.common);
  const std::vector<std::string> poseWarnings = mannequin::poseWarnings(options.pose);
  for (const std::string& w : poseWarnings) logWarning(w);

  auto made = mannequin::makeMannequin(options, terminalProgress());
  if (!made) return reportError(made.error(), o.common);
  for (const std::string& w : made->warnings)
    if (std::ranges::find(poseWarnings, w) == poseWarnings.end()) logWarning(w);
  if (auto ok = writeOutputs(o, *made); !ok) return reportError(ok.error(), o.common);

  const SubjectTruth& t = made->truth;
  const SubjectDimensions d = t.dimensions.value_or(SubjectDimensions{});
  if (o.common.json) {
    nlohmann::json landmarks = nlohmann::json::object();
    for (const auto& [id, p] : t.landmarksMm) landmarks[std::string(landmarkName(id))] = vec3(p);
    printJson(
        {{"status", "ok"},
         {"mesh", o.out},
         {"truth", o.truth},
         {"subject_id", t.subjectId},
         {"side", o.side},
         {"preset", o.preset},
         {"seed", o.seed ? nlohmann::json(*o.seed) : nlohmann::json(nullptr)},
         {"resolution_mm", o.resolutionMm},
         {"vertices", made->mesh.vertexCount()},
         {"faces", made->mesh.faceCount()},
         {"pose_deg", t.pose},
         {"dimensions_mm",
          {{"d1", d.d1Mm}, {"d2", d.d2Mm}, {"d3", d.d3Mm}, {"d4", d.d4Mm}, {"t", d.tMm}}},
         {"joint_centres_mm",
          {{"SC", vec3(t.joints.scMm)},
           {"GH", vec3(t.joints.ghMm)},
           {"elbow", vec3(t.joints.elbowMm)},
           {"wrist", vec3(t.joints.wristMm)}}},
         {"landmarks_mm", landmarks},
         {"warnings", made->warnings},
         {"seconds", {{"level_set", made->stats.fillSeconds}, {"mesh", made->stats.meshSeconds}}}});
    return kExitOk;
  }
  fmt::print("{}: {} vertices, {} faces at {} mm ({} arm, {})\n", o.out, made->mesh.vertexCount(),
             made->mesh.faceCount(), o.resolutionMm, o.side, o.preset);
  fmt::print("{}: truth: d1 {:.1f}  d2 {:.1f}  d3 {:.1f}  d4 {:.1f}  t {:.1f} mm\n", o.truth,
             d.d1Mm, d.d2Mm, d.d3Mm, d.d4Mm, d.tMm);
  return kExitOk;
}

std::string presetList() {
  std::string s;
  for (const mannequin::Preset& p : mannequin::presets()) s += " " + std::string(p.name);
  return s;
}

std::string keyList() {
  std::string s;
  for (const mannequin::ParameterKey& k : mannequin::parameterKeys())
    s += fmt::format("  {:<24} {} ({}–{} mm)\n", k.key, k.description, k.minMm, k.maxMm);
  return s;
}

}  // namespace

void addMannequinCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<MannequinCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mannequin",
      "Make a parametric virtual subject: a closed upper-body mesh in the scan posture (spec "
      "§1) and its ground truth (joint centres, landmarks P1-P11, axes A1-A5, d1-d4, t)");
  cmd->footer(fmt::format(
      "The body is an implicit surface of blended anatomical primitives meshed with OpenVDB at\n"
      "--resolution. Mesh frame: standing subject, +x its right, +y anterior, +z up, mm, origin "
      "on\n"
      "the floor below the jugular notch. The truth JSON (docs/formats.md) is in the same frame.\n"
      "Presets (ANSUR II percentiles, docs/mannequin.md):{}\n"
      "Measurements for --set KEY=MM (joint-centre lengths d1, d3, d4; girths and breadths on the\n"
      "skin):\n{}"
      "Pose: ABDUCTION,ELBOW_FLEXION,INTERNAL_ROTATION in degrees; the protocol range is 30-40,\n"
      "80-100, 0-20 (outside it a warning is given; accepted: 0-{:.0f}, {:.0f}-{:.0f}, "
      "{:.0f}-{:.0f}).\n"
      "--seed N varies every measurement not set by hand by about 2 % and the shape details\n"
      "(docs/mannequin.md lists what varies); the same seed gives the same file.\n"
      "Exit codes: 0 ok, 2 bad usage (names the option), 4 processing failed.\n"
      "Example: exofit mannequin --preset female_p50 --side left --pose 35,90,10 --seed 3 \\\n"
      "           --set upper_arm_length=290 --resolution 1 --out subject.ply --truth subject.json",
      presetList(), keyList(), mannequin::kMaxAbductionDeg, mannequin::kMinElbowFlexionDeg,
      mannequin::kMaxElbowFlexionDeg, mannequin::kMinInternalRotationDeg,
      mannequin::kMaxInternalRotationDeg));
  cmd->add_option("--preset", o->preset, "Body measurements to start from (see the list below)")
      ->default_str("male_p50");
  cmd->add_option("--set", o->sets, "Override one measurement, KEY=VALUE in mm (repeatable)");
  cmd->add_option("--pose", o->pose, "Scanned arm: abduction,elbow flexion,internal rotation, deg")
      ->default_str("35,90,10");
  cmd->add_option("--side", o->side, "The scanned (posed) arm")
      ->check(CLI::IsMember({"left", "right"}))
      ->default_str("right");
  cmd->add_option("--resolution", o->resolutionMm, "Voxel size of the mesher, mm (0.5-3)")
      ->default_str("1");
  cmd->add_option("--seed", o->seed, "Reproducible small random variation of the body");
  cmd->add_option("--out", o->out, "Mesh file to write (.ply binary, .stl, .obj, .off, .3mf)")
      ->required();
  cmd->add_option("--truth", o->truth, "Ground-truth JSON to write")->required();
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runMannequin(*o); }; });
}

}  // namespace exofit::cli
