// SPDX-License-Identifier: GPL-3.0-or-later
// Design stage 3: the device's workspaces in the three shoulder variants against the subject's
// workspace, |R ∩ M| and P(k) ([PM18] §4–5, spec §4). Every cloud and hull is written in the
// scan's frame (mm), like every other geometry file of the output folder.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "design_stages.h"
#include "exofit/core/angles.h"
#include "exofit/core/atomic_file.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/mocap_io.h"
#include "exofit/io/params_json.h"
#include "exofit/io/point_cloud_io.h"
#include "exofit/pipeline/version.h"
#include "exofit/workspace/anatomical_workspace.h"
#include "exofit/workspace/device_workspace.h"
#include "exofit/workspace/fit_plot.h"

namespace exofit::pipeline::detail {

namespace fs = std::filesystem;
using kinematics::Variant;
using nlohmann::json;

namespace {

// Normal active ranges of motion of the shoulder and elbow (American Academy of Orthopaedic
// Surgeons, "Joint Motion: Method of Measuring and Recording", 1965; Greene & Heckman, "The
// Clinical Measurement of Joint Motion", AAOS 1994): flexion 180°, extension 60°, abduction
// 180°, internal rotation 70°, external rotation 90°, elbow flexion 150°. Adduction past the
// body (30°) and the clavicle's elevation range (−5…+30° about the scan pose) are our
// assumptions, stated in docs/design.md. The sign of humeral rotation follows the chain
// (γ4 < 0 turns the forearm outward, as the device's Table 4 range −100…20° suggests).
JointRanges humanReferenceRanges() {
  return {JointRange{radians(-5.0), radians(30.0)},    // γ1 clavicle, about the scan pose
          JointRange{radians(-30.0), radians(180.0)},  // γ2 abduction
          JointRange{radians(-60.0), radians(180.0)},  // γ3 flexion
          JointRange{radians(-90.0), radians(70.0)},   // γ4 humeral rotation
          JointRange{radians(0.0), radians(150.0)}};   // γ5 elbow flexion
}

constexpr double kMm3PerM3 = 1e9;

// Base frame (mm) → the scan's frame (mm). For a left arm the base frame is mirrored, so faces
// are turned over to stay outward.
struct BaseToScan {
  const SubjectParameters& p;
  Eigen::Vector3d operator()(const Eigen::Vector3d& base) const {
    return p.bodyFromSource.inverse() * toBodyFrame(p.baseFrame, base);
  }
  bool flips() const { return p.side == Side::Left; }
};

Vertices toScan(const Vertices& base, const BaseToScan& map) {
  Vertices out(base.rows(), 3);
  for (Eigen::Index i = 0; i < base.rows(); ++i)
    out.row(i) = map(base.row(i).transpose()).transpose();
  return out;
}

Mesh toScan(const Mesh& base, const BaseToScan& map) {
  Mesh out;
  out.vertices = toScan(base.vertices, map);
  out.faces = base.faces;
  if (map.flips()) out.faces.col(1).swap(out.faces.col(2));
  return out;
}

Status writeCloud(const fs::path& path, const Vertices& pointsScan) {
  PointCloud cloud;
  cloud.points = pointsScan;
  return io::writePointCloud(path, cloud);
}

std::string variantLabel(Variant v) {
  switch (v) {
    case Variant::NoClavicle:
      return "no clavicle";
    case Variant::CoronalClavicle:
      return "coronal clavicle";
    case Variant::TransverseClavicle:
      return "transverse clavicle";
  }
  return "?";
}

}  // namespace

Result<StageKey> workspaceKey(StageContext& c) {
  StageKey key("workspace");
  key.add("exofit", c.build);
  if (Status s = key.addFile("params", c.outDir / kParamsFile); !s)
    return std::unexpected(s.error());
  key.add("sobol_poses", fmt::format("{}", c.options.workspacePoses));
  if (!c.options.mocap.empty()) {
    if (Status s = key.addFile("mocap", c.options.mocap); !s) return std::unexpected(s.error());
    key.add("markers", c.options.markerPreset);
  }
  return key;
}

Result<StageOutput> runWorkspaceStage(StageContext& c) {
  auto params = io::readParams(c.outDir / kParamsFile);
  if (!params) return std::unexpected(params.error());
  const BaseToScan map{*params};
  std::error_code ec;
  fs::create_directories(c.outDir / kWorkspaceDir, ec);
  if (ec)
    return fail(
        ErrorCode::OutputWriteFailed,
        fmt::format("{}: cannot create ({})", (c.outDir / kWorkspaceDir).string(), ec.message()));

  workspace::DeviceWorkspaceOptions options;
  options.sweep.sampling = workspace::SweepSampling::QuasiRandom;
  options.sweep.sequence = workspace::QuasiRandomSequence::Sobol;
  options.sweep.samples = c.options.workspacePoses;
  options.sweep.threads = c.options.threads;
  // One thread per triangulation: the stage runs beside the parts, which keep the cores busy,
  // and CGAL's parallel insertion costs 1.6-1.9x the CPU time of sequential insertion
  // (docs/performance.md, "Workspace"); sequential insertion also gives the same cells, in the
  // same order, on every run.
  options.fit.hull.threads = 1;
  StageOutput out;
  json human;
  std::optional<workspace::WorkspaceSolid> humanSolid;
  const auto report = [&c](double fraction) {
    if (c.progress) c.progress("workspace", fraction);
  };

  // R: the subject's workspace.
  report(0.02);
  Vertices humanCloudBase;
  if (!c.options.mocap.empty()) {
    auto mocap = io::readMocap(c.options.mocap);
    if (!mocap) return std::unexpected(mocap.error());
    auto preset = c.options.markerPreset.empty()
                      ? workspace::detectMarkerSetPreset(mocap->trajectories, params->side)
                      : workspace::findMarkerSetPreset(c.options.markerPreset);
    if (!preset) return std::unexpected(withContext(preset.error(), c.options.mocap.string()));
    workspace::AnatomicalCloudOptions cloudOptions = preset->options;
    cloudOptions.side = params->side;
    auto cloud = workspace::computeAnatomicalCloud(mocap->trajectories, cloudOptions);
    if (!cloud) return std::unexpected(withContext(cloud.error(), c.options.mocap.string()));
    humanCloudBase = cloud->cloud.points;
    auto solid = workspace::computeHumanWorkspace(humanCloudBase, options.fit);
    if (!solid) return std::unexpected(withContext(solid.error(), "human workspace"));
    humanSolid = std::move(*solid);
    human = {{"source", "mocap"},
             {"description", fmt::format("motion capture {} (marker set {}; {} of {} frames kept)",
                                         c.options.mocap.filename().string(), preset->name,
                                         cloud->cloud.size(), cloud->framesTotal)},
             {"sampling", fmt::format("{} frames", cloud->cloud.size())}};
  } else {
    DeviceConfig humanDevice = params->device;
    humanDevice.jointRanges = humanReferenceRanges();
    auto model =
        workspace::computeDeviceWorkspace(*params, humanDevice, Variant::CoronalClavicle, options);
    if (!model) return std::unexpected(withContext(model.error(), "human workspace model"));
    humanCloudBase = model->sweep.cloud.points;
    humanSolid = std::move(model->solid);
    human = {{"source", "model"},
             {"description",
              "modelled: the subject's own chain with normal human joint ranges (AAOS; "
              "docs/design.md), no motion capture given"},
             {"sampling", model->sweep.sampling}};
  }
  report(0.25);
  human["points"] = humanCloudBase.rows();
  human["volume_m3"] = humanSolid->volumeMm3() / kMm3PerM3;
  human["hull_radius_mm"] = humanSolid->hull.alphaRadiusMm;
  human["cloud"] = "workspace/human_cloud.ply";
  human["hull"] = "workspace/human_hull.ply";
  if (Status s = writeCloud(c.outDir / "workspace/human_cloud.ply", toScan(humanCloudBase, map));
      !s)
    return std::unexpected(s.error());
  if (Status s =
          io::writeMesh(c.outDir / "workspace/human_hull.ply", toScan(humanSolid->solid, map));
      !s)
    return std::unexpected(s.error());
  out.outputs.insert(out.outputs.end(), {"workspace/human_cloud.ply", "workspace/human_hull.ply"});

  // M: the device in each shoulder variant.
  json devices = json::array();
  std::vector<workspace::FitCurve> curves;
  const Variant variants[] = {Variant::NoClavicle, Variant::CoronalClavicle,
                              Variant::TransverseClavicle};
  int done = 0;
  for (const Variant v : variants) {
    auto device = workspace::computeDeviceWorkspace(*params, params->device, v, options);
    if (!device)
      return std::unexpected(
          withContext(device.error(), fmt::format("{} workspace", variantLabel(v))));
    auto fit = workspace::fitDeviceWorkspace(*device, *humanSolid, options.fit);
    if (!fit)
      return std::unexpected(withContext(fit.error(), fmt::format("{} fit", variantLabel(v))));
    const std::string name(kinematics::variantName(v));
    const std::string cloudFile = fmt::format("workspace/device_{}_cloud.ply", name);
    const std::string hullFile = fmt::format("workspace/device_{}_hull.ply", name);
    if (Status s = writeCloud(c.outDir / cloudFile, toScan(device->sweep.cloud.points, map)); !s)
      return std::unexpected(s.error());
    if (Status s = io::writeMesh(c.outDir / hullFile, toScan(device->solid.solid, map)); !s)
      return std::unexpected(s.error());
    out.outputs.insert(out.outputs.end(), {cloudFile, hullFile});
    devices.push_back({{"variant", name},
                       {"label", variantLabel(v)},
                       {"sampling", device->sweep.sampling},
                       {"points", device->sweep.poses},
                       {"volume_m3", device->volumeMm3() / kMm3PerM3},
                       {"hull_radius_mm", device->solid.hull.alphaRadiusMm},
                       {"intersection_m3", fit->index.intersectionMm3 / kMm3PerM3},
                       {"intersection_check_m3", fit->columnIntersectionMm3 / kMm3PerM3},
                       {"p0", fit->index.p0()},
                       {"p1", fit->index.p1()},
                       {"cloud", cloudFile},
                       {"hull", hullFile}});
    curves.push_back({.label = variantLabel(v), .p0 = fit->index.p0(), .p1 = fit->index.p1()});
    report(0.25 + 0.7 * static_cast<double>(++done) / 3.0);
  }
  workspace::FitPlotOptions plot;
  plot.title = fmt::format("P(k) of {} against {} workspace", params->subjectId,
                           human.value("source", "") == "mocap" ? "the measured" : "the modelled");
  for (const char* file : {"workspace/fit.svg", "workspace/fit.png"}) {
    if (Status s = workspace::writeFitPlot(c.outDir / file, curves, plot); !s)
      return std::unexpected(s.error());
    out.outputs.emplace_back(file);
  }
  const json doc = {
      {"schema", "exofit.fit"},
      {"schema_version", 1},
      {"units", {{"length", "mm"}, {"volume", "m3"}}},
      {"frame", "scan"},
      {"subject_id", params->subjectId},
      {"params_file", kParamsFile},
      {"human", human},
      {"devices", devices},
      {"selected_variant", "coronal"},
      {"hull_method", std::string(workspace::hullMethodName(options.fit.hull.method))},
      {"notes",
       {"Volumes are of concave hulls (Delaunay cells with circumradius ≤ R, R the smallest that "
        "leaves a closed, manifold, one-piece surface; [PM18] §5). |R ∩ M| is exact "
        "(corefinement of the two closed surfaces) and checked by vertical columns."}}};
  if (Status s = writeFileAtomically(c.outDir / kFitFile, doc.dump(1) + "\n"); !s)
    return std::unexpected(s.error());
  out.outputs.emplace_back(kFitFile);
  const json& coronal = devices[1];
  out.note = fmt::format("human {:.3f} m³; coronal device {:.3f} m³, P(0) {:.2f}, P(1) {:.2f}",
                         human["volume_m3"].get<double>(), coronal["volume_m3"].get<double>(),
                         coronal["p0"].get<double>(), coronal["p1"].get<double>());
  return out;
}

}  // namespace exofit::pipeline::detail
