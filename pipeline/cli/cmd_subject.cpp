// SPDX-License-Identifier: GPL-3.0-or-later
// exofit subject --makehuman DIR: a virtual subject with ground truth from MakeHuman's assets.
#include <fmt/format.h>

#include <charconv>
#include <map>
#include <numbers>
#include <set>

#include "cli_support.h"
#include "commands.h"
#include "exofit/core/atomic_file.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "exofit/mannequin/makehuman_subject.h"
#include "exofit/pipeline/version.h"

namespace exofit::cli {

namespace {

using namespace exofit::mannequin;

constexpr double kDeg = std::numbers::pi / 180.0;

struct SubjectOptions {
  std::string makehumanDir;
  std::vector<std::string> sets;       // KEY=VALUE
  std::vector<std::string> targets;    // PATH=WEIGHT
  std::vector<std::string> modifiers;  // NAME=VALUE
  std::string pose;                    // "ABD,FLEX,INTROT" or "rest"; empty: default or random
  std::string side;                    // empty: left, or random with --random-seed
  std::string id;
  std::optional<std::uint64_t> seed;
  bool allowAnomaly = false;
  bool listTargets = false;
  std::string out;
  std::string truth;
  CommonOptions common;
};

Result<double> parseNumber(std::string_view text, std::string_view what) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    return fail(ErrorCode::InvalidArgument,
                fmt::format("{}: '{}' is not a number", what, std::string(text)));
  return value;
}

// "KEY=VALUE" → (KEY, number).
Result<std::pair<std::string, double>> parseAssignment(const std::string& text,
                                                       std::string_view option) {
  const std::size_t eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("{} {}: expected KEY=VALUE, e.g. {} gender=1", option, text, option));
  auto value =
      parseNumber(std::string_view(text).substr(eq + 1), fmt::format("{} {}", option, text));
  if (!value) return std::unexpected(value.error());
  return std::pair{text.substr(0, eq), *value};
}

// Applies the --set values to `m`. Races that are not set share what the set ones leave, in
// proportion to their previous values, as MakeHuman's race sliders do.
Status applySets(const std::vector<std::string>& sets, MakeHumanMacros& m) {
  std::map<std::string, double*> slots{
      {"gender", &m.gender},   {"age", &m.age},       {"muscle", &m.muscle},
      {"weight", &m.weight},   {"height", &m.height}, {"proportions", &m.proportions},
      {"african", &m.african}, {"asian", &m.asian},   {"caucasian", &m.caucasian}};
  std::set<std::string> racesSet;
  for (const std::string& text : sets) {
    auto kv = parseAssignment(text, "--set");
    if (!kv) return std::unexpected(kv.error());
    auto [key, value] = *kv;
    if (key == "age-years") {
      if (value < 25.0)
        return fail(ErrorCode::InvalidArgument,
                    fmt::format("--set age-years={}: the staged assets build adults of 25 years "
                                "or more",
                                value));
      key = "age";
      value = ageFromYears(value);
    }
    const auto slot = slots.find(key);
    if (slot == slots.end())
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--set {}: unknown parameter '{}'; use gender, age, age-years, "
                              "muscle, weight, height, proportions, african, asian, caucasian",
                              text, key));
    *slot->second = value;
    if (key == "african" || key == "asian" || key == "caucasian") racesSet.insert(key);
  }
  if (racesSet.empty() || racesSet.size() == 3) return {};
  double given = 0.0, rest = 0.0;
  for (const char* race : {"african", "asian", "caucasian"})
    (racesSet.contains(race) ? given : rest) += *slots.at(race);
  if (given > 1.0 + 1e-9)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("the race shares set add up to {} > 1", given));
  const int unset = 3 - static_cast<int>(racesSet.size());
  for (const char* race : {"african", "asian", "caucasian"})
    if (!racesSet.contains(race))
      *slots.at(race) = rest > 0.0 ? *slots.at(race) * (1.0 - given) / rest : (1.0 - given) / unset;
  return {};
}

Result<std::optional<ArmPose>> parseArmPose(const std::string& text) {
  if (text == "rest") return std::optional<ArmPose>{};
  std::vector<double> angles;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    auto value = parseNumber(std::string_view(text).substr(start, comma - start),
                             fmt::format("--pose {}", text));
    if (!value) return std::unexpected(value.error());
    angles.push_back(*value);
    start = comma + 1;
  }
  if (angles.size() != 3)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("--pose {}: expected three angles ABD,FLEX,INTROT in degrees (e.g. "
                            "35,90,10) or 'rest'",
                            text));
  return std::optional<ArmPose>{ArmPose{.abductionRad = angles[0] * kDeg,
                                        .elbowFlexionRad = angles[1] * kDeg,
                                        .internalRotationRad = angles[2] * kDeg}};
}

// The subject options: defaults or a random draw, then everything given on the command line.
Result<MakeHumanSubjectOptions> subjectOptions(const SubjectOptions& o) {
  MakeHumanSubjectOptions s = o.seed ? randomMakeHumanOptions(*o.seed) : MakeHumanSubjectOptions{};
  if (Status ok = applySets(o.sets, s.macros); !ok) return std::unexpected(ok.error());
  for (const std::string& text : o.targets) {
    auto kv = parseAssignment(text, "--target");
    if (!kv) return std::unexpected(kv.error());
    s.targets.push_back({kv->first, kv->second});
  }
  for (const std::string& text : o.modifiers) {
    auto kv = parseAssignment(text, "--modifier");
    if (!kv) return std::unexpected(kv.error());
    std::erase_if(s.modifiers, [&](const ModifierValue& m) { return m.name == kv->first; });
    s.modifiers.push_back({kv->first, kv->second});
  }
  if (!o.pose.empty()) {
    auto pose = parseArmPose(o.pose);
    if (!pose) return std::unexpected(pose.error());
    s.pose = *pose;
  }
  if (!o.side.empty()) s.side = *parseSide(o.side);
  if (!o.id.empty()) s.subjectId = o.id;
  s.anomaly = o.allowAnomaly ? AnomalyPolicy::Warn : AnomalyPolicy::Refuse;
  return s;
}

// True when `output` would land inside the asset folder `assets` (an input never changes).
bool insideFolder(const std::filesystem::path& output, const std::filesystem::path& assets) {
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::weakly_canonical(assets, ec);
  if (ec || !std::filesystem::is_directory(folder, ec)) return false;
  const std::filesystem::path file = std::filesystem::weakly_canonical(output, ec);
  if (ec) return false;
  const std::filesystem::path relative = file.lexically_relative(folder);
  return !relative.empty() && *relative.begin() != "..";
}

int listTargets(const MakeHumanAssets& assets, const CommonOptions& common) {
  std::set<std::string> modifiers;
  for (const auto& [name, file] : assets.targets) {
    const std::string stem = name.substr(name.rfind('/') + 1);
    for (const char* suffix : {"-incr.target", "-decr.target"})
      if (stem.ends_with(suffix)) modifiers.insert(stem.substr(0, stem.size() - 12));
  }
  if (common.json) {
    nlohmann::json targets = nlohmann::json::array();
    for (const auto& [name, file] : assets.targets) targets.push_back(name);
    printJson({{"status", "ok"}, {"targets", targets}, {"modifiers", modifiers}});
    return kExitOk;
  }
  fmt::print("{} targets in {}:\n", assets.targets.size(), (assets.directory / "targets").string());
  for (const auto& [name, file] : assets.targets) fmt::print("  {}\n", name);
  fmt::print("modifiers (--modifier NAME=VALUE, VALUE in [-1, 1]):\n");
  for (const std::string& m : modifiers) fmt::print("  {}\n", m);
  return kExitOk;
}

nlohmann::json vecJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void printSummary(const SubjectOptions& o, const MakeHumanSubject& s) {
  const SubjectTruth& t = s.truth;
  const SubjectDimensions& d = *t.dimensions;
  if (o.common.json) {
    nlohmann::json targets = nlohmann::json::array();
    for (const auto& target : s.appliedTargets)
      targets.push_back({{"name", target.name}, {"weight", target.weight}});
    printJson({{"status", "ok"},
               {"subject_id", t.subjectId},
               {"side", std::string(sideName(t.side))},
               {"mesh",
                {{"file", o.out},
                 {"units", "mm"},
                 {"vertices", s.mesh.vertexCount()},
                 {"triangles", s.mesh.faceCount()}}},
               {"truth_file", o.truth},
               {"applied_targets", targets},
               {"parameters", t.parameters},
               {"pose_deg", t.pose},
               {"dimensions_mm",
                {{"d1", d.d1Mm}, {"d2", d.d2Mm}, {"d3", d.d3Mm}, {"d4", d.d4Mm}, {"t", d.tMm}}},
               {"joint_centres_mm",
                {{"SC", vecJson(t.joints.scMm)},
                 {"GH", vecJson(t.joints.ghMm)},
                 {"elbow", vecJson(t.joints.elbowMm)},
                 {"wrist", vecJson(t.joints.wristMm)}}},
               {"warnings", s.warnings}});
    return;
  }
  fmt::print("{}: MakeHuman body, {} arm posed, {} targets\n", t.subjectId, sideName(t.side),
             s.appliedTargets.size());
  fmt::print(
      "  stature {:.1f} mm; SC–GH {:.1f} mm (coronal d1 {:.1f}), GH–elbow d3 {:.1f}, "
      "elbow–wrist d4 {:.1f}, d2 {:.1f}, t {:.1f} mm\n",
      t.parameters.at("stature_mm"), t.parameters.at("sc_gh_3d_mm"), d.d1Mm, d.d3Mm, d.d4Mm, d.d2Mm,
      d.tMm);
  fmt::print(
      "  pose: abduction {:.1f}°, elbow flexion {:.1f}°, internal rotation {:.1f}° "
      "(rest {:.1f}°, {:.1f}°, {:.1f}°)\n",
      t.pose.at("abduction_deg"), t.pose.at("elbow_flexion_deg"),
      t.pose.at("internal_rotation_deg"), t.pose.at("rest_abduction_deg"),
      t.pose.at("rest_elbow_flexion_deg"), t.pose.at("rest_internal_rotation_deg"));
  fmt::print("  rig SC lies {:.1f} mm behind the skin; P1 is the skin point in front of it\n",
             t.parameters.at("sc_skin_depth_mm"));
  fmt::print(
      "  wrote {} ({} vertices, mm, MakeHuman axes: +Y up, +Z anterior, +X subject's "
      "left, floor y = 0) and {}\n",
      o.out, s.mesh.vertexCount(), o.truth);
}

int runSubject(const SubjectOptions& o) {
  if (!o.listTargets && (o.out.empty() || o.truth.empty()))
    return reportError({ErrorCode::InvalidArgument,
                        "give both --out MESH.ply and --truth TRUTH.json (or --list-targets)"},
                       o.common);
  if (!o.listTargets && (o.out == o.truth || sameFile(o.out, o.truth)))
    return reportError({ErrorCode::InvalidArgument, "--out and --truth name the same file"},
                       o.common);
  // Bad usage is reported before the assets are read.
  if (!o.listTargets) {
    const auto format = io::meshFormatFromPath(o.out);
    if (!format || *format == io::MeshFormat::Gltf || *format == io::MeshFormat::Glb)
      return reportError({ErrorCode::InvalidArgument,
                          fmt::format("--out {}: write .ply, .stl, .obj, .off or .3mf", o.out)},
                         o.common);
  }
  if (!o.listTargets)
    for (const std::string& output : {o.out, o.truth}) {
      if (insideFolder(output, o.makehumanDir))
        return reportError({ErrorCode::InvalidArgument,
                            fmt::format("{}: the output would land inside the MakeHuman asset "
                                        "folder {}, which is an input; write elsewhere",
                                        output, o.makehumanDir)},
                           o.common);
      const std::filesystem::path folder = std::filesystem::path(output).parent_path();
      if (!folder.empty() && !std::filesystem::is_directory(folder))
        return reportError({ErrorCode::OutputWriteFailed,
                            fmt::format("{}: the folder {} does not exist; create it first", output,
                                        folder.string())},
                           o.common);
    }
  auto options = subjectOptions(o);
  if (!options) return reportError(options.error(), o.common);
  if (Status ok = validateMakeHumanOptions(*options); !ok && !o.listTargets)
    return reportError(ok.error(), o.common);
  const ProgressCallback progress = terminalProgress();
  progress("load assets", 0.0);
  auto assets = loadMakeHumanAssets(o.makehumanDir);
  if (!assets) return reportError(assets.error(), o.common);
  progress("load assets", 1.0);
  if (o.listTargets) return listTargets(*assets, o.common);

  auto subject = buildMakeHumanSubject(*assets, *options, progress);
  if (!subject) return reportError(subject.error(), o.common);
  for (const std::string& warning : subject->warnings) logWarning(warning);

  subject->truth.generator = fmt::format("exofit {} subject --makehuman", pipeline::kVersion);
  if (o.seed) subject->truth.provenance["random_seed"] = std::to_string(*o.seed);
  progress("write", 0.0);
  if (Status ok = io::writeMesh(o.out, subject->mesh); !ok)
    return reportError(ok.error(), o.common);
  if (Status ok = io::writeTruth(o.truth, subject->truth); !ok) {
    std::error_code ignored;
    std::filesystem::remove(o.out, ignored);  // no mesh without its truth
    return reportError(ok.error(), o.common);
  }
  progress("write", 1.0);
  printSummary(o, *subject);
  return kExitOk;
}

}  // namespace

void addSubjectCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<SubjectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "subject",
      "Build a virtual subject with ground truth from MakeHuman's CC0 assets: morph the hm08 "
      "body, pose the scanned arm, write the skin mesh and the truth file");
  cmd->footer(R"(What it does:
  Applies MakeHuman's macro targets (its 1.x interpolation rule) and any extra targets to the hm08
  base mesh, finds the rig's joint centres (means of the joint-cube vertices), poses one arm by
  linear blend skinning (rotations about the rest-pose elbow and GH) and keeps the skin ("body"
  group, hm08 vertex numbering). The truth file holds SC, GH, elbow and wrist centres, P1 (the
  skin point in front of the rig SC, which lies 5-7 cm deep), P4/P4', P5, P6, P8, P11, axes A1-A5,
  d1-d4, t, the body frame, pose angles and every applied target. docs/makehuman.md.

Parameters (--set KEY=VALUE, all in [0, 1], default 0.5):
  gender       0 female ... 1 male
  age          0.5 = 25 years ... 1 = 90 years (years = 25 + 130 (age - 0.5)); below 0.5 is
               refused (the child targets are not in the staged assets); or age-years=40
  muscle       0 minimal, 0.5 average, 1 maximal tone (changes arm thickness, not joints)
  weight       0 minimal, 0.5 average, 1 maximal mass (changes arm thickness, not joints)
  height       realistic adults: men 0.3-0.7 (158-202 cm), women 0.4-0.65 (152-181 cm);
               0.5 gives 173 / 159 cm; outside those ranges dwarfs and giants (a warning)
  proportions  0 uncommon, 0.5 regular, 1 idealised
  african, asian, caucasian   race shares (default 1/3 each; unset ones share the remainder)
  age > 0.5 with muscle > 0.5, weight > 0.5 and height < 0.5 hits two nearly empty upstream
  height targets and is refused unless --allow-upstream-anomaly.
Modifiers (--modifier NAME=VALUE, VALUE in [-1, 1]): e.g. measure-upperarm-length,
  measure-lowerarm-length, measure-shoulder-dist, measure-upperarm-circ, measure-wrist-circ,
  l-upperarm-fat, torso-scale-horiz; MakeHuman's arm is short against ANSUR II
  (measure-upperarm-length=0.6 corrects it). --list-targets shows them all.
Pose (--pose ABD,FLEX,INTROT, degrees): shoulder abduction in the frontal plane, elbow flexion
  (0 = straight), humeral internal rotation; default 35,90,10; the method's scan posture is
  30-40, 80-100, 0-20 (outside it: a warning); 'rest' keeps MakeHuman's rest pose (~41, ~45, ~-4).
Output: the mesh in mm in MakeHuman's axes (+Y up, +Z anterior, +X the subject's LEFT, floor at
  y = 0); the truth's body_from_mesh maps it to the body frame (+x right, +y anterior, +z up).
--random-seed N draws a varied, realistic subject (gender, age 25-70, shape, races, arm
  proportions toward ANSUR II, scan pose, side); explicit options override the draw.

Exit codes: 0 ok, 2 bad usage (parameters, pose), 3 bad input (asset files), 4 failure.
Examples:
  exofit subject --makehuman ../shared/data/makehuman-hm08 --set gender=1 --set height=0.6 \
      --modifier measure-upperarm-length=0.6 --pose 35,90,10 --side right \
      --id male_tall --out male_tall.ply --truth male_tall.truth.json
  exofit subject --makehuman ../shared/data/makehuman-hm08 --random-seed 7 \
      --out s7.ply --truth s7.truth.json --json)");
  cmd->add_option("--makehuman", o->makehumanDir,
                  "MakeHuman asset folder (3dobjs/base.obj, rigs/, targets/, mesh_metadata/)")
      ->required();
  cmd->add_option("--set", o->sets, "Macro parameter KEY=VALUE (repeatable)")
      ->expected(1)
      ->take_all();
  cmd->add_option("--target", o->targets,
                  "Extra target PATH=WEIGHT, PATH below targets/ (repeatable)")
      ->expected(1)
      ->take_all();
  cmd->add_option("--modifier", o->modifiers, "Slider modifier NAME=VALUE in [-1, 1] (repeatable)")
      ->expected(1)
      ->take_all();
  cmd->add_option("--pose", o->pose, "ABD,FLEX,INTROT in degrees, or 'rest' (default 35,90,10)");
  cmd->add_option("--side", o->side, "The posed (scanned) arm (default left)")
      ->check(CLI::IsMember({"left", "right"}));
  cmd->add_option("--id", o->id, "Subject name stored in the truth");
  cmd->add_option("--random-seed", o->seed, "Draw varied realistic parameters from this seed");
  cmd->add_flag("--allow-upstream-anomaly", o->allowAnomaly,
                "Build the corner with nearly empty upstream height targets (with a warning)");
  cmd->add_flag("--list-targets", o->listTargets,
                "List the folder's targets and modifiers and exit");
  cmd->add_option("--out", o->out, "Output mesh (.ply, .stl, .obj, .off, .3mf), mm");
  cmd->add_option("--truth", o->truth, "Output truth file (JSON, mm)");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runSubject(*o); }; });
}

}  // namespace exofit::cli
