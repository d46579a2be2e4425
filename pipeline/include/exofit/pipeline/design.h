// SPDX-License-Identifier: GPL-3.0-or-later
// exofit design: from one scan to a whole design in one output folder, stage by stage
// (landmarks → params → workspaces and fit → parts → report), each stage cached by what it read
// and how it was asked, so a re-run after a landmark override recomputes only what changed.
// Stages talk through the files they write: every stage can be resumed from the folder alone.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/units.h"

namespace exofit::pipeline {

// The stages in the order they run.
enum class DesignStage { Landmarks, Params, Workspace, Parts, Report };
inline constexpr int kDesignStageCount = 5;
std::string_view designStageName(DesignStage stage);  // "landmarks", "params", …

// Where the human workspace of the fit comes from.
enum class HumanWorkspaceSource {
  Model,          // the subject's own chain with normal human joint ranges (docs/design.md)
  MotionCapture,  // a motion-capture trial of the subject (--mocap)
};

// Which shoulder the parts use.
enum class ShoulderChoice {
  Serial,    // the serial chain's joint bosses on A2 and A4 ([PM18])
  Scissors,  // the spherical scissors mechanism centred on GH ([C19])
};

// How the scan is closed into a skin for the parts (docs/cadgen.md, "Closed skin").
enum class SkinChoice {
  Auto,       // the filled scan when it is a valid solid, else the alpha wrap (about 50 s)
  FillFirst,  // also repair crossing faces (about 1 s); rebuild on the wrap when a part fails
};

struct DesignOptions {
  std::filesystem::path scan = {};       // the input scan (never modified)
  std::filesystem::path outDir = {};     // created if missing
  SideRequest side = SideRequest::Auto;  // the scanned arm
  std::optional<LengthUnit> units = {};  // the scan's unit; inferred when empty
  std::filesystem::path device = {};     // DEVICE.json; empty = the papers' values
  std::filesystem::path overrides = {};  // hand-placed landmarks; empty = none
  std::filesystem::path mocap = {};      // C3D/TRC/CSV trial; empty = modelled human
  std::string markerPreset = {};         // mocap marker names preset; empty = detect
  long workspacePoses = 100000;          // Sobol poses per workspace sweep (a grid defeats the
                                         // automatic hull radius: docs/workspace.md)
  ShoulderChoice shoulder = ShoulderChoice::Serial;  // shoulder of the parts
  SkinChoice skin = SkinChoice::Auto;                // how the scan is closed for the parts
  double partVoxelMm = 1.0;  // level-set resolution of the skin-fitted parts (docs/design.md)
  bool skipParts = false;  // stop before the parts stage (landmarks, fit and report only)
  bool useCache = true;                  // false: recompute every stage
  int threads = 0;                       // worker threads; 0 = all cores
  std::string subjectId = {};            // empty = the scan's file stem
};

// What happened to one stage.
enum class StageOutcome { Computed, Reused, Failed, NotRun };
std::string_view stageOutcomeName(StageOutcome outcome);  // "computed", "reused", …

struct StageRun {
  DesignStage stage = DesignStage::Landmarks;
  StageOutcome outcome = StageOutcome::NotRun;
  double seconds = 0.0;                             // wall time of this run (reading the cache too)
  std::vector<std::filesystem::path> outputs = {};  // relative to the output folder
  std::string note = {};                            // one line for people (what was found, why)
};

// The key figures of a design, for summaries and batch tables.
struct DesignFigures {
  std::string side = {};  // "left" / "right"
  double d1Mm = 0, d2Mm = 0, d3Mm = 0, d4Mm = 0, tMm = 0;
  std::string landmarkStatus = {};  // "ok", "low_confidence"
  double landmarkConfidence = 0.0;
  double humanVolumeM3 = 0.0, deviceVolumeM3 = 0.0, intersectionM3 = 0.0;
  double p0 = 0.0, p1 = 0.0;  // of the device variant in DEVICE.json (coronal default)
  int partCount = 0;
  int gateFailures = 0;
  int fitFailures = 0;  // parts through the gate whose skin fit fails or that carry a FIT note
};

struct DesignResult {
  std::vector<StageRun> stages = {};
  DesignFigures figures = {};
  std::optional<Error> failure = {};  // the first failing stage's error (stages after it NotRun)
  std::filesystem::path report = {};  // report.html (also written after a failure, if possible)
  double seconds = 0.0;
};

// Called when a stage starts (fraction 0) and as it progresses, and once more when it ends.
using StageProgress =
    std::function<void(DesignStage stage, double fraction, std::string_view note)>;

// Runs every stage into options.outDir. Never throws for bad input: a stage failure is returned
// in DesignResult::failure with the stage's named error; earlier outputs stay valid. Errors
// returned directly (the run could not start): InvalidArgument (output folder is the scan or
// not writable), FileNotFound.
Result<DesignResult> runDesign(const DesignOptions& options, const StageProgress& progress = {});

}  // namespace exofit::pipeline
