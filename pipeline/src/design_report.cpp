// SPDX-License-Identifier: GPL-3.0-or-later
// Design stage 5: report.html from the files in the output folder. The report reads only what
// the stages wrote (so a report is the same whether a stage ran now or was reused) and shows
// whatever exists, so that a run that stopped early still explains itself.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "design_stages.h"
#include "exofit/core/angles.h"
#include "exofit/core/transform.h"
#include "exofit/io/file_hash.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/params_json.h"
#include "exofit/pipeline/report_html.h"
#include "exofit/pipeline/version.h"
#include "file_text.h"

namespace exofit::pipeline::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string readText(const fs::path& path) { return readFileText(path).value_or(std::string{}); }

std::optional<json> readJson(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  json doc = json::parse(readText(path), nullptr, false);
  if (doc.is_discarded()) return std::nullopt;
  return doc;
}

// A string field, or "" when absent, null or not a string.
std::string str(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// A number field, or `fallback` when absent, null or not a number.
double num(const json& j, const char* key, double fallback = 0.0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string mm(double v) { return fmt::format("{:.1f}", v); }
std::string fixed2(double v) { return fmt::format("{:.2f}", v); }

std::string fileSize(const fs::path& path) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  if (ec) return "";
  if (bytes > 1024 * 1024) return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1048576.0);
  if (bytes > 1024) return fmt::format("{:.0f} kB", static_cast<double>(bytes) / 1024.0);
  return fmt::format("{} B", bytes);
}

// Plain words for a landmark confidence.
std::string confidenceWords(double c) {
  if (c >= 0.7) return "sure";
  if (c >= 0.3) return "fair: check it in the 3D view";
  return "doubtful: check it and correct it if needed";
}

Mesh transformed(const Mesh& mesh, const Rigid3& targetFromSource) {
  Mesh out = mesh;
  out.vertices = transformPoints(targetFromSource, mesh.vertices);
  return out;
}

struct Folder {
  fs::path dir = {};
  std::optional<io::LandmarksDocument> landmarks = {};
  std::optional<SubjectParameters> params = {};
  std::optional<json> fit = {};
  std::optional<json> parts = {};
};

Folder readFolder(const fs::path& dir) {
  Folder f{.dir = dir};
  if (auto l = io::readLandmarks(dir / kLandmarksFile)) f.landmarks = std::move(*l);
  if (auto p = io::readParams(dir / kParamsFile)) f.params = std::move(*p);
  f.fit = readJson(dir / kFitFile);
  f.parts = readJson(dir / kPartsFile);
  return f;
}

const char* kLandmarkColor = "#d62728";

void addScanAndLandmarks(StageContext& c, const Folder& f, ReportDocument& doc) {
  if (!f.landmarks) return;
  const LandmarkResult& r = f.landmarks->result;
  const Rigid3 bodyFromScan = r.frame.bodyFromScan;
  doc.scanFromBody = bodyFromScan.inverse();
  if (auto scan = c.scanMm()) {
    ReportMesh m{.name = "scan", .layer = "scan", .color = "#d9c3a5", .pickable = true};
    m.mesh = transformed(decimateForView(**scan, 150000), bodyFromScan);
    doc.meshes.push_back(std::move(m));
  }
  for (const auto& [id, l] : r.landmarks) {
    doc.markers.push_back(
        ReportMarker{.name = std::string(landmarkName(id)),
                     .positionMm = bodyFromScan * l.positionMm,
                     .color = l.source == LandmarkSource::Override ? "#ff7f0e" : kLandmarkColor});
  }
  const std::pair<const char*, const Axis*> axes[] = {{"A1", &r.axes.a1},
                                                      {"A2", &r.axes.a2},
                                                      {"A3", &r.axes.a3},
                                                      {"A4", &r.axes.a4},
                                                      {"A5", &r.axes.a5}};
  for (const auto& [name, axis] : axes)
    doc.axes.push_back(ReportAxis{.name = name,
                                  .pointMm = bodyFromScan * axis->pointMm,
                                  .direction = bodyFromScan.linear() * axis->direction,
                                  .halfLengthMm = 110.0});
}

void addMeshFile(const fs::path& dir, const std::string& relative, const std::string& name,
                 const std::string& layer, const std::string& color, double opacity,
                 const Rigid3& bodyFromFile, ReportDocument& doc) {
  io::MeshReadOptions read;
  read.units = LengthUnit::Millimetre;
  read.requireManifold = false;
  read.requireBodySize = false;
  auto loaded = io::readMesh(dir / relative, read);
  if (!loaded) return;
  ReportMesh m{.name = name, .layer = layer, .color = color, .opacity = opacity};
  m.mesh = transformed(decimateForView(loaded->mesh, 60000), bodyFromFile);
  doc.meshes.push_back(std::move(m));
}

ReportSection stagesSection(const DesignResult& soFar) {
  ReportSection s{.id = "run", .heading = "Run"};
  ReportTable t{.caption = "Stages", .header = {"stage", "outcome", "time s", "what happened"}};
  for (const StageRun& r : soFar.stages) {
    t.rows.push_back({std::string(designStageName(r.stage)),
                      std::string(stageOutcomeName(r.outcome)), fmt::format("{:.2f}", r.seconds),
                      r.note});
    t.rowStatus.push_back(r.outcome == StageOutcome::Failed   ? 3
                          : r.outcome == StageOutcome::NotRun ? 2
                                                              : 1);
  }
  s.tables.push_back(std::move(t));
  s.paragraphs.push_back(
      "A stage is reused when what it read and how it was asked are unchanged (cache in "
      ".cache/); its files are then exactly those of the run that made them.");
  return s;
}

ReportSection landmarksSection(const Folder& f) {
  ReportSection s{.id = "landmarks", .heading = "Landmarks and axes"};
  if (!f.landmarks) {
    s.paragraphs.push_back("No landmarks: the landmark stage did not finish (see Run).");
    return s;
  }
  const LandmarkResult& r = f.landmarks->result;
  s.paragraphs.push_back(fmt::format(
      "Scanned arm: {} (frame confidence {:.2f}). Detection status: {}; the least sure landmark "
      "has confidence {:.2f}. Positions are in the scan's own frame, mm.",
      sideName(r.frame.side), r.frame.confidence,
      r.status == DetectionStatus::Ok ? "every landmark found with good confidence"
                                      : "every landmark found, some with low confidence",
      r.overallConfidence));
  for (const std::string& w : r.warnings) s.paragraphs.push_back("Warning: " + w);
  ReportTable t{.caption = "Landmarks",
                .header = {"landmark", "x mm", "y mm", "z mm", "source", "confidence",
                           "in plain words", "measured by"}};
  for (const auto& [id, l] : r.landmarks) {
    t.rows.push_back({std::string(landmarkName(id)), mm(l.positionMm.x()), mm(l.positionMm.y()),
                      mm(l.positionMm.z()), std::string(landmarkSourceName(l.source)),
                      fixed2(l.confidence), confidenceWords(l.confidence), l.measure});
    t.rowStatus.push_back(l.confidence >= 0.7 ? 1 : l.confidence >= 0.3 ? 2 : 3);
  }
  s.tables.push_back(std::move(t));
  ReportTable j{.caption = "Joint centres (scan frame, mm)", .header = {"joint", "x", "y", "z"}};
  const std::pair<const char*, Eigen::Vector3d> joints[] = {{"SC", r.joints.scMm},
                                                            {"GH (P4′)", r.joints.ghMm},
                                                            {"elbow", r.joints.elbowMm},
                                                            {"wrist (P8)", r.joints.wristMm}};
  for (const auto& [name, p] : joints) j.rows.push_back({name, mm(p.x()), mm(p.y()), mm(p.z())});
  s.tables.push_back(std::move(j));
  ReportTable a{.caption = "Axes (scan frame): point mm, unit direction",
                .header = {"axis", "joint", "point", "direction"}};
  const std::tuple<const char*, const char*, const Axis*> axes[] = {
      {"A1", "clavicle (SC)", &r.axes.a1},
      {"A2", "abduction", &r.axes.a2},
      {"A3", "humeral rotation (ring)", &r.axes.a3},
      {"A4", "flexion", &r.axes.a4},
      {"A5", "elbow", &r.axes.a5}};
  for (const auto& [name, what, axis] : axes)
    a.rows.push_back({name, what,
                      fmt::format("{:.1f}, {:.1f}, {:.1f}", axis->pointMm.x(), axis->pointMm.y(),
                                  axis->pointMm.z()),
                      fmt::format("{:.3f}, {:.3f}, {:.3f}", axis->direction.x(),
                                  axis->direction.y(), axis->direction.z())});
  s.tables.push_back(std::move(a));
  const std::pair<const char*, const char*> pictures[] = {
      {"coronal.png", "Coronal construction: silhouette contour, L1–L3, P2–P4 and P4′"},
      {"elbow.png", "Elbow plane: contour, arm edges, P9, P10, L6, A3 and P11"},
      {"sternum.png", "Sternum relief: both SC bulges and P1"},
      {"axes_front.png", "Landmarks and axes, front view"},
      {"axes_side.png", "Landmarks and axes, side view"}};
  for (const auto& [file, caption] : pictures) {
    const fs::path path = f.dir / kLandmarkPicturesDir / file;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) continue;
    s.images.push_back(ReportImage{.caption = caption,
                                   .bytes = readText(path),
                                   .linkHref = (fs::path(kLandmarkPicturesDir) / file).string()});
  }
  return s;
}

std::string flagWords(const QualityFlag& flag) {
  return fmt::format("{}: {}", flag.severity == FlagSeverity::Warning ? "Check" : "Note",
                     flag.message);
}

ReportSection paramsSection(const Folder& f) {
  ReportSection s{.id = "params", .heading = "Parameters"};
  if (!f.params) {
    s.paragraphs.push_back("No parameters: the params stage did not finish (see Run).");
    return s;
  }
  const SubjectParameters& p = *f.params;
  const SubjectDimensions& d = p.dimensions;
  ReportTable dims{.caption = "Subject dimensions ([PM18] §3, spec §3.1)",
                   .header = {"quantity", "value", "unit", "what it is"}};
  dims.rows = {{"d1", mm(d.d1Mm), "mm", "SC → GH (clavicle)"},
               {"d2", mm(d.d2Mm), "mm", "GH below SC (vertical)"},
               {"d3", mm(d.d3Mm), "mm", "GH → elbow (upper arm)"},
               {"d4", mm(d.d4Mm), "mm", "elbow → wrist (forearm)"},
               {"t", mm(d.tMm), "mm", "upper-arm half-thickness at the A3 ring"},
               {"ring inner radius", mm(p.ringInnerRadiusMm), "mm", "t + ring clearance"}};
  s.tables.push_back(std::move(dims));
  const ChainDimensions& c = p.chain;
  ReportTable chain{.caption = "Chain lengths ([PM18] Table 1)", .header = {"length", "mm"}};
  const std::pair<const char*, double> lengths[] = {
      {"x1", c.x1Mm}, {"y1", c.y1Mm}, {"z1", c.z1Mm}, {"c1", c.c1Mm}, {"c2", c.c2Mm},
      {"h1", c.h1Mm}, {"h2", c.h2Mm}, {"b1", c.b1Mm}, {"b2", c.b2Mm}, {"t", c.tMm},
      {"e1", c.e1Mm}, {"a1", c.a1Mm}, {"a2", c.a2Mm}, {"m", c.mMm}};
  for (const auto& [name, v] : lengths) chain.rows.push_back({name, mm(v)});
  s.tables.push_back(std::move(chain));
  ReportTable joints{.caption = "Joints: range of the device and angle in the scan pose",
                     .header = {"joint", "min deg", "max deg", "scan pose deg"}};
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = p.jointRanges[static_cast<size_t>(i)];
    joints.rows.push_back({std::string(jointName(i)), fmt::format("{:.1f}", degrees(r.minRad)),
                           fmt::format("{:.1f}", degrees(r.maxRad)),
                           fmt::format("{:.1f}", degrees(p.restAnglesRad[i]))});
  }
  s.tables.push_back(std::move(joints));
  if (p.qualityFlags.empty()) {
    s.paragraphs.push_back("No quality flags: the geometry follows every rule the method checks.");
  } else {
    ReportTable flags{.caption = "Quality flags", .header = {"flag", "in plain words"}};
    for (const QualityFlag& q : p.qualityFlags) {
      flags.rows.push_back({q.code, flagWords(q)});
      flags.rowStatus.push_back(q.severity == FlagSeverity::Warning ? 2 : 0);
    }
    s.tables.push_back(std::move(flags));
  }
  return s;
}

ReportSection workspaceSection(const Folder& f) {
  ReportSection s{.id = "workspace", .heading = "Workspaces and fit"};
  if (!f.fit) {
    s.paragraphs.push_back("No fit: the workspace stage did not finish (see Run).");
    return s;
  }
  const json& fit = *f.fit;
  const json human = fit.value("human", json::object());
  s.paragraphs.push_back(fmt::format("Human workspace: {} ({} points, {}). Volume {:.4f} m³.",
                                     human.value("description", ""), human.value("points", 0),
                                     human.value("sampling", ""), human.value("volume_m3", 0.0)));
  s.paragraphs.push_back(
      "P(k) = (1 − k)·|R ∩ M|/|R| + k·|R ∩ M|/|M| ([PM18] eq. 1): P(0) is the share of the "
      "person's workspace the device lets them reach, P(1) the share of the device's workspace "
      "the person can use.");
  ReportTable t{.caption = "Device workspaces against the human workspace",
                .header = {"device variant", "sampling", "volume m³", "∩ human m³",
                           "∩ check m³ (columns)", "P(0)", "P(1)", "hull R mm"}};
  const std::string selected = fit.value("selected_variant", "");
  for (const json& d : fit.value("devices", json::array())) {
    t.rows.push_back(
        {d.value("variant", "") + (d.value("variant", "") == selected ? " (this device)" : ""),
         d.value("sampling", ""), fmt::format("{:.4f}", d.value("volume_m3", 0.0)),
         fmt::format("{:.4f}", d.value("intersection_m3", 0.0)),
         fmt::format("{:.4f}", d.value("intersection_check_m3", 0.0)), fixed2(d.value("p0", 0.0)),
         fixed2(d.value("p1", 0.0)), mm(d.value("hull_radius_mm", 0.0))});
    t.rowStatus.push_back(d.value("variant", "") == selected ? 1 : 0);
  }
  s.tables.push_back(std::move(t));
  for (const char* name : {"workspace/fit.svg"}) {
    const fs::path path = f.dir / name;
    std::error_code ec;
    if (fs::is_regular_file(path, ec))
      s.images.push_back(ReportImage{.caption = "P(k) over k for each device variant",
                                     .mimeType = "image/svg+xml",
                                     .bytes = readText(path),
                                     .linkHref = name});
  }
  for (const std::string& note : fit.value("notes", std::vector<std::string>{}))
    s.paragraphs.push_back(note);
  return s;
}

ReportSection partsSection(const Folder& f) {
  ReportSection s{.id = "parts", .heading = "Parts"};
  if (!f.parts) {
    s.paragraphs.push_back("No parts: the parts stage did not finish (see Run).");
    return s;
  }
  const json& doc = *f.parts;
  ReportTable t{.caption = "Parts and the print gate",
                .header = {"part", "role", "file", "volume cm³", "mass g", "print gate",
                           "min wall mm", "skin gap mean (p5–p95) mm", "notes"}};
  int failures = 0;
  for (const json& p : doc.value("parts", json::array())) {
    const json gate = p.value("gate", json::object());
    const bool passed = gate.value("passed", false);
    failures += passed ? 0 : 1;
    std::string gateText = passed ? "passed" : "FAILED";
    if (!passed)
      for (const json& c : gate.value("checks", json::array()))
        if (str(c, "outcome") == "failed")
          gateText += fmt::format(": {} {}", str(c, "criterion"), str(c, "detail"));
    std::string gap;
    if (p.contains("fit") && p["fit"].is_object())
      gap = fmt::format("{:.2f} ({:.2f}–{:.2f}){}", num(p["fit"], "mean_mm"),
                        num(p["fit"], "p5_mm"), num(p["fit"], "p95_mm"),
                        p["fit"].value("passed", true) ? "" : " outside tolerance");
    std::string notes;
    for (const json& n : p.value("notes", json::array()))
      if (n.is_string()) notes += (notes.empty() ? "" : "; ") + n.get<std::string>();
    const std::string file = str(p, "file");
    const json& wall = gate.contains("min_wall_mm") ? gate["min_wall_mm"] : json();
    t.rows.push_back({str(p, "name"), str(p, "role"), file,
                      fmt::format("{:.1f}", num(p, "volume_cm3")),
                      fmt::format("{:.1f}", num(p, "mass_g")), gateText,
                      wall.is_number() ? fixed2(wall.get<double>()) : "", gap, notes});
    t.rowStatus.push_back(passed ? 1 : 3);
    if (!file.empty())
      s.links.push_back({.label = file, .href = file, .note = fileSize(f.dir / file)});
  }
  for (const json& failure : doc.value("failures", json::array()))
    if (failure.is_string()) s.paragraphs.push_back("Not made: " + failure.get<std::string>());
  s.paragraphs.insert(
      s.paragraphs.begin(),
      failures == 0
          ? "Every part passed the print gate: closed, manifold, consistently oriented, free of "
            "self-intersections, walls at least the minimum, in millimetres."
          : fmt::format("{} part(s) failed the print gate: do not print them as they are.",
                        failures));
  s.tables.push_back(std::move(t));
  if (doc.contains("scissors") && doc["scissors"].is_object()) {
    const json& ssm = doc["scissors"];
    ReportTable m{.caption = "Scissors shoulder mechanism ([C19]): first contacts over θ2",
                  .header = {"quantity", "value"}};
    m.rows = {{"rhombi n", fmt::format("{}", num(ssm, "rhombi"))},
              {"link curvature α, deg", fixed2(num(ssm, "alpha_deg"))},
              {"intrusive angle β, deg", fixed2(num(ssm, "beta_deg"))},
              {"sphere radius, mm", mm(num(ssm, "sphere_radius_mm"))},
              {"innermost layer to shoulder skin, mm", mm(num(ssm, "skin_clearance_mm"))},
              {"θ2 min: formula 2nβ / first contact, deg",
               fmt::format("{:.1f} / {}", num(ssm, "theta2_min_formula_deg"),
                           ssm.contains("theta2_min_contact_deg") &&
                                   ssm["theta2_min_contact_deg"].is_number()
                               ? fmt::format("{:.1f}", ssm["theta2_min_contact_deg"].get<double>())
                               : std::string("none"))},
              {"θ2 max: formula 2nθ2′ / first contact, deg",
               fmt::format("{:.1f} / {}", num(ssm, "theta2_max_formula_deg"),
                           ssm.contains("theta2_max_contact_deg") &&
                                   ssm["theta2_max_contact_deg"].is_number()
                               ? fmt::format("{:.1f}", ssm["theta2_max_contact_deg"].get<double>())
                               : std::string("none"))}};
    s.tables.push_back(std::move(m));
  }
  s.links.push_back(
      {.label = kAssemblyFile, .href = kAssemblyFile, .note = "every part in place, mm (3MF)"});
  return s;
}

ReportSection filesSection(const fs::path& dir) {
  ReportSection s{.id = "files", .heading = "Files"};
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path rel = it->path().lexically_relative(dir);
    if (rel.begin()->string() == ".cache" || !it->is_regular_file()) continue;
    if (rel.filename().string().find(".tmp") != std::string::npos) continue;
    files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& rel : files)
    s.links.push_back(
        {.label = rel.generic_string(), .href = rel.generic_string(), .note = fileSize(dir / rel)});
  return s;
}

}  // namespace

Result<StageKey> reportKey(StageContext& c, const DesignResult& soFar) {
  StageKey key("report");
  key.add("exofit", c.build).add("scan", c.scanSha256);
  for (const char* file : {kLandmarksFile, kParamsFile, kFitFile, kPartsFile}) {
    const fs::path path = c.outDir / file;
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) {
      if (Status s = key.addFile(file, path); !s) return std::unexpected(s.error());
    } else {
      key.add(file, "absent");
    }
  }
  for (const StageRun& r : soFar.stages)
    if (r.outcome == StageOutcome::Failed || r.outcome == StageOutcome::NotRun)
      key.add(designStageName(r.stage), r.note.empty() ? "not run" : r.note);
  return key;
}

namespace {

// The headline figures of a design folder already read.
DesignFigures figuresOf(const Folder& f) {
  DesignFigures out;
  if (f.landmarks) {
    out.side = std::string(sideName(f.landmarks->result.frame.side));
    out.landmarkStatus = std::string(detectionStatusName(f.landmarks->result.status));
    out.landmarkConfidence = f.landmarks->result.overallConfidence;
  }
  if (f.params) {
    const SubjectDimensions& d = f.params->dimensions;
    out.d1Mm = d.d1Mm;
    out.d2Mm = d.d2Mm;
    out.d3Mm = d.d3Mm;
    out.d4Mm = d.d4Mm;
    out.tMm = d.tMm;
  }
  if (f.fit) {
    out.humanVolumeM3 = f.fit->value("human", json::object()).value("volume_m3", 0.0);
    const std::string selected = f.fit->value("selected_variant", "");
    for (const json& d : f.fit->value("devices", json::array()))
      if (d.value("variant", "") == selected) {
        out.deviceVolumeM3 = d.value("volume_m3", 0.0);
        out.intersectionM3 = d.value("intersection_m3", 0.0);
        out.p0 = d.value("p0", 0.0);
        out.p1 = d.value("p1", 0.0);
      }
  }
  if (f.parts)
    for (const json& p : f.parts->value("parts", json::array())) {
      ++out.partCount;
      if (!p.value("gate", json::object()).value("passed", false)) {
        ++out.gateFailures;
        continue;
      }
      bool fits = !p.contains("fit") || !p["fit"].is_object() || p["fit"].value("passed", true);
      for (const json& note : p.value("notes", json::array()))
        fits = fits && !(note.is_string() && note.get<std::string>().starts_with("FIT:"));
      if (!fits) ++out.fitFailures;
    }
  return out;
}

}  // namespace

Result<StageOutput> runReportStage(StageContext& c, const DesignResult& soFar) {
  const Folder f = readFolder(c.outDir);
  ReportDocument doc;
  const std::string subject = f.params && !f.params->subjectId.empty()
                                  ? f.params->subjectId
                                  : c.options.scan.stem().string();
  doc.title = fmt::format("exofit design: {}", subject);
  doc.subtitle = fmt::format("scan {} (sha256 {}…) · exofit {}", c.options.scan.filename().string(),
                             c.scanSha256.substr(0, 12), kVersion);
  doc.scanSha256 = c.scanSha256;
  const StageRun* failed = nullptr;
  for (const StageRun& r : soFar.stages)
    if (r.outcome == StageOutcome::Failed) failed = &r;
  const DesignFigures figures = figuresOf(f);
  if (failed) {
    doc.status = 3;
    doc.statusText =
        fmt::format("Stopped at the {} stage: {}", designStageName(failed->stage), failed->note);
  } else {
    doc.status =
        figures.gateFailures > 0 || figures.fitFailures > 0 || figures.landmarkStatus != "ok" ? 2
                                                                                              : 1;
    bool partsRun = true;
    for (const StageRun& r : soFar.stages)
      if (r.stage == DesignStage::Parts && r.outcome == StageOutcome::NotRun) partsRun = false;
    doc.statusText = fmt::format(
        "{} arm · landmarks {} · P(0) {:.2f}, P(1) {:.2f} · {}", figures.side,
        figures.landmarkStatus == "ok" ? "found" : "found, some doubtful", figures.p0, figures.p1,
        partsRun ? fmt::format("{} parts, {} failing the print gate, {} the skin fit",
                               figures.partCount, figures.gateFailures, figures.fitFailures)
                 : std::string("parts not made (--skip-parts)"));
  }
  addScanAndLandmarks(c, f, doc);
  if (f.landmarks) {
    const Rigid3 bodyFromScan = f.landmarks->result.frame.bodyFromScan;
    if (f.parts)
      for (const json& p : f.parts->value("parts", json::array()))
        if (!str(p, "file").empty())
          addMeshFile(c.outDir, str(p, "file"), str(p, "name"), "parts", "#4878a8", 1.0,
                      bodyFromScan, doc);
    if (f.fit) {
      const json human = f.fit->value("human", json::object());
      if (!human.value("hull", "").empty())
        addMeshFile(c.outDir, human.value("hull", ""), "human workspace", "workspace: human",
                    "#2ca02c", 0.25, bodyFromScan, doc);
      const std::string selected = f.fit->value("selected_variant", "");
      for (const json& d : f.fit->value("devices", json::array()))
        if (d.value("variant", "") == selected && !d.value("hull", "").empty())
          addMeshFile(c.outDir, d.value("hull", ""), "device workspace", "workspace: device",
                      "#9467bd", 0.2, bodyFromScan, doc);
    }
    doc.hiddenLayers = {"workspace: human", "workspace: device"};
  }
  doc.sections.push_back(stagesSection(soFar));
  doc.sections.push_back(landmarksSection(f));
  doc.sections.push_back(paramsSection(f));
  doc.sections.push_back(workspaceSection(f));
  doc.sections.push_back(partsSection(f));
  doc.sections.push_back(filesSection(c.outDir));
  if (Status s = writeReportHtml(c.outDir / kReportFile, doc); !s)
    return std::unexpected(s.error());
  return StageOutput{.outputs = {kReportFile},
                     .note = fmt::format("{} objects in the 3D view, {} sections",
                                         doc.meshes.size() + doc.markers.size() + doc.axes.size(),
                                         doc.sections.size() + 1)};
}

DesignFigures readFigures(const fs::path& outDir) { return figuresOf(readFolder(outDir)); }

}  // namespace exofit::pipeline::detail
