// SPDX-License-Identifier: GPL-3.0-or-later
// exofit batch MANIFEST.csv --out DIR: `exofit design` over a cohort (pipeline/batch.h).
#include <fmt/format.h>

#include <cstdio>

#include "cli_support.h"
#include "commands.h"
#include "exofit/pipeline/batch.h"

namespace exofit::cli {

namespace {

struct BatchCommandOptions {
  std::string manifest;
  std::string out;
  int jobs = 1;
  bool restart = false;
  bool skipParts = false;
  long poses = 100000;
  double voxelMm = 1.0;
  CommonOptions common;
};

int runBatchCommand(const BatchCommandOptions& o) {
  auto subjects = pipeline::readBatchManifest(o.manifest);
  if (!subjects) return reportError(subjects.error(), o.common);
  pipeline::BatchOptions options{.outDir = o.out, .jobs = o.jobs, .resume = !o.restart};
  options.extraDesignArguments = {"--poses", fmt::format("{}", o.poses), "--voxel",
                                  fmt::format("{}", o.voxelMm)};
  if (o.skipParts) options.extraDesignArguments.emplace_back("--skip-parts");
  const auto progress = [&o](const pipeline::BatchOutcome& r, int done, int total) {
    if (o.common.json) return;
    std::fprintf(stderr, "exofit: [%d/%d] %s: %s%s%s (%.1f s)\n", done, total,
                 r.subject.subject.c_str(), std::string(batchStatusName(r.status)).c_str(),
                 r.message.empty() ? "" : ": ", r.message.c_str(), r.seconds);
  };
  auto outcomes = pipeline::runBatch(*subjects, options, progress);
  if (!outcomes) return reportError(outcomes.error(), o.common);
  int failed = 0;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : *outcomes) {
    failed += r.status == pipeline::BatchStatus::Failed ? 1 : 0;
    rows.push_back({{"subject", r.subject.subject},
                    {"status", std::string(batchStatusName(r.status))},
                    {"exit_code", r.exitCode},
                    {"error_code", r.errorCode},
                    {"message", r.message},
                    {"seconds", r.seconds}});
  }
  if (o.common.json) {
    printJson({{"status", failed ? "partial" : "ok"},
               {"subjects", rows},
               {"failed", failed},
               {"summary_csv", o.out + "/summary.csv"},
               {"index_html", o.out + "/index.html"}});
  } else {
    fmt::print("{} subjects, {} failed. Summary: {}/summary.csv, reports: {}/index.html\n",
               outcomes->size(), failed, o.out, o.out);
  }
  // Some subjects failing is a result, not a batch failure; all failing is.
  return failed > 0 && failed == static_cast<int>(outcomes->size()) ? kExitProcessing : kExitOk;
}

}  // namespace

void addBatchCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<BatchCommandOptions>();
  CLI::App* cmd =
      app.add_subcommand("batch", "Run exofit design for every subject of a CSV manifest");
  cmd->footer(
      "MANIFEST.csv has a header row; columns (any order, only scan required):\n"
      "  subject, scan, side (auto|left|right), units (auto|mm|cm|dm|m), device, override, mocap\n"
      "Relative paths are relative to the manifest's folder. Each subject runs as its own\n"
      "`exofit design` process into DIR/<subject>/; --jobs run at once. Subjects already done\n"
      "with the same input files and options are skipped (re-run after an interruption), a\n"
      "failing subject is reported and the others continue. Writes DIR/summary.csv (status,\n"
      "key parameters, P(0), P(1), part count, gate failures, stage times) and DIR/index.html.\n"
      "Exit codes: 0 done (some subjects may have failed: see summary.csv), 2 bad usage,\n"
      "3 bad manifest, 4 every subject failed.\n"
      "Example: exofit batch cohort.csv --out out/cohort --jobs 2");
  cmd->add_option("manifest", o->manifest, "CSV manifest of the cohort")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output folder (one subfolder per subject)")->required();
  cmd->add_option("--jobs", o->jobs, "Subjects run at once")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--poses", o->poses, "Sobol poses per workspace sweep")
      ->check(CLI::Range(1000L, 5000000L))
      ->capture_default_str();
  cmd->add_option("--voxel", o->voxelMm, "Resolution of the skin-fitted parts, mm")
      ->check(CLI::Range(0.2, 3.0))
      ->capture_default_str();
  cmd->add_flag("--skip-parts", o->skipParts, "Stop every design before the parts stage");
  cmd->add_flag("--restart", o->restart, "Run every subject again, even those already done");
  addJsonFlag(*cmd, o->common);
  cmd->callback([&runner, o] { runner = [o] { return runBatchCommand(*o); }; });
}

}  // namespace exofit::cli
