// SPDX-License-Identifier: GPL-3.0-or-later
// exofit design: stage order, cache, log file and progress. The stages themselves are in
// design_<stage>.cpp.
#include "exofit/pipeline/design.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "design_stages.h"
#include "exofit/core/atomic_file.h"
#include "exofit/io/file_hash.h"
#include "exofit/io/mesh_io.h"
#include "exofit/pipeline/version.h"

namespace exofit::pipeline {

namespace fs = std::filesystem;

std::string_view designStageName(DesignStage stage) {
  switch (stage) {
    case DesignStage::Landmarks:
      return "landmarks";
    case DesignStage::Params:
      return "params";
    case DesignStage::Workspace:
      return "workspace";
    case DesignStage::Parts:
      return "parts";
    case DesignStage::Report:
      return "report";
  }
  return "?";
}

std::string_view stageOutcomeName(StageOutcome outcome) {
  switch (outcome) {
    case StageOutcome::Computed:
      return "computed";
    case StageOutcome::Reused:
      return "reused";
    case StageOutcome::Failed:
      return "failed";
    case StageOutcome::NotRun:
      return "not_run";
  }
  return "?";
}

namespace detail {

Result<const Mesh*> StageContext::scanMm() {
  if (!scan_) {
    io::MeshReadOptions read;
    read.units = options.units;
    read.requireManifold = false;  // scanner reconstructions often have a few non-manifold edges
    auto loaded = io::readMesh(options.scan, read);
    if (!loaded) return std::unexpected(loaded.error());
    scan_ = std::move(loaded->mesh);
    scanUnit = loaded->units.unit;
    scanUnitInferred = loaded->unitSource == io::UnitSource::Inferred;
  }
  return &*scan_;
}

}  // namespace detail

namespace {

using Clock = std::chrono::steady_clock;

// log.txt: every line of this run with its time, rewritten atomically after each stage so
// that the file on disk is always whole.
class RunLog {
 public:
  explicit RunLog(fs::path path) : path_(std::move(path)) {}
  void line(std::string_view level, std::string_view text) {
    const std::lock_guard lock(mutex_);
    const auto now =
        std::chrono::floor<std::chrono::milliseconds>(std::chrono::system_clock::now());
    text_ += fmt::format("{:%Y-%m-%dT%H:%M:%S}Z {:<7} {}\n", now, level, text);
  }
  void flush() {
    const std::lock_guard lock(mutex_);
    (void)writeFileAtomically(path_, text_);  // a log that cannot be written must not stop a run
  }

 private:
  fs::path path_;
  std::string text_;
  std::mutex mutex_;
};

std::string_view levelName(LogLevel level) {
  switch (level) {
    case LogLevel::Debug:
      return "debug";
    case LogLevel::Info:
      return "info";
    case LogLevel::Warning:
      return "warning";
    case LogLevel::Error:
      return "error";
  }
  return "info";
}

Status checkOptions(const DesignOptions& o) {
  std::error_code ec;
  if (!fs::exists(o.scan, ec))
    return fail(ErrorCode::FileNotFound, fmt::format("{}: no such scan file", o.scan.string()));
  if (!fs::is_regular_file(o.scan, ec))
    return fail(ErrorCode::NotARegularFile,
                fmt::format("{}: is not a regular file", o.scan.string()));
  if (o.outDir.empty())
    return fail(ErrorCode::InvalidArgument, "no output folder given (--out DIR)");
  if (fs::exists(o.outDir, ec) && !fs::is_directory(o.outDir, ec))
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("{}: exists and is not a folder; give a folder for --out", o.outDir.string()));
  for (const fs::path* input : {&o.scan, &o.device, &o.overrides, &o.mocap}) {
    if (input->empty()) continue;
    if (!fs::exists(*input, ec))
      return fail(ErrorCode::FileNotFound, fmt::format("{}: no such file", input->string()));
    const fs::path absolute = fs::weakly_canonical(*input, ec);
    const fs::path out = fs::weakly_canonical(o.outDir, ec);
    const auto [endOut, at] = std::mismatch(out.begin(), out.end(), absolute.begin());
    if (endOut == out.end())
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("{}: an input lies inside the output folder {}; design would "
                              "overwrite it. Choose another --out",
                              input->string(), o.outDir.string()));
  }
  if (o.workspacePoses < 1000 || o.workspacePoses > 5000000)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("{} workspace poses is outside 1000…5000000", o.workspacePoses));
  fs::create_directories(o.outDir, ec);
  if (ec)
    return fail(
        ErrorCode::OutputWriteFailed,
        fmt::format("{}: cannot create the output folder ({})", o.outDir.string(), ec.message()));
  return {};
}

// The version and the first digits of the running executable's SHA-256, hashed once per process
// (a batch runs many designs): every stage key holds it, so a rebuilt exofit recomputes.
const std::string& buildId() {
  static const std::string id = [] {
    std::string b(kVersion);
    if (const auto exe = io::sha256File("/proc/self/exe")) {
      b += '+';
      b.append(*exe, 0, 16);
    }
    return b;
  }();
  return id;
}

}  // namespace

Result<DesignResult> runDesign(const DesignOptions& options, const StageProgress& progress) {
  const auto started = Clock::now();
  if (Status s = checkOptions(options); !s) return std::unexpected(s.error());
  auto sha = io::sha256File(options.scan);
  if (!sha) return std::unexpected(sha.error());

  RunLog runLog(options.outDir / detail::kLogFile);
  runLog.line("info", fmt::format("exofit design {} -> {}", options.scan.string(),
                                  options.outDir.string()));
  runLog.line("info", fmt::format("scan sha256 {}", *sha));
  // Library warnings go to the log and on to wherever they went before.
  LogSink previous;
  previous = setLogSink([&runLog, &previous](LogLevel level, std::string_view message) {
    runLog.line(levelName(level), message);
    if (previous) previous(level, message);
  });
  struct RestoreSink {
    LogSink* previous;
    ~RestoreSink() { setLogSink(*previous); }
  } restore{&previous};

  detail::StageContext context{
      .options = options, .outDir = options.outDir, .scanSha256 = *sha, .build = buildId()};
  const StageCache cache(options.outDir);
  DesignResult result;

  using KeyFn = Result<StageKey> (*)(detail::StageContext&);
  using RunFn = Result<detail::StageOutput> (*)(detail::StageContext&);
  struct Step {
    DesignStage stage;
    KeyFn key;
    RunFn run;
  };
  const Step steps[] = {
      {DesignStage::Landmarks, &detail::landmarksKey, &detail::runLandmarksStage},
      {DesignStage::Params, &detail::paramsKey, &detail::runParamsStage},
      {DesignStage::Workspace, &detail::workspaceKey, &detail::runWorkspaceStage},
      {DesignStage::Parts, &detail::partsKey, &detail::runPartsStage},
  };

  // One stage: reused when its key is fresh, else run and recorded. The progress and log of
  // stages that run side by side are serialised here.
  std::mutex progressMutex;
  struct StepResult {
    StageRun run = {};
    std::optional<Error> failure = {};
  };
  auto runStep = [&](detail::StageContext& ctx, DesignStage stage, auto&& keyOf, auto&& runIt,
                     bool showFractions) {
    StepResult step{.run = StageRun{.stage = stage}};
    StageRun& run = step.run;
    const auto t0 = Clock::now();
    const std::string name(designStageName(stage));
    auto report = [&](double fraction, std::string_view note) {
      const std::lock_guard lock(progressMutex);
      if (progress) progress(stage, fraction, note);
    };
    ctx.progress = [report, showFractions](std::string_view, double fraction) {
      // 1.0 is kept for the end of the stage, which carries its note.
      if (showFractions) report(std::clamp(fraction, 0.0, 0.999), {});
    };
    report(0.0, {});
    auto key = keyOf(ctx);
    if (key && options.useCache && cache.isFresh(*key)) {
      run.outcome = StageOutcome::Reused;
      run.outputs = cache.recordedOutputs(*key);
      run.note = "unchanged inputs: reused";
    } else if (!key) {
      run.outcome = StageOutcome::Failed;
      step.failure = key.error();
    } else {
      cache.invalidate(name);
      auto out = runIt(ctx);
      if (!out) {
        run.outcome = StageOutcome::Failed;
        step.failure = out.error();
      } else {
        run.outcome = StageOutcome::Computed;
        run.outputs = out->outputs;
        run.note = out->note;
        if (Status s = cache.record(*key, out->outputs); !s) {
          run.outcome = StageOutcome::Failed;
          step.failure = s.error();
        }
      }
    }
    run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (run.outcome == StageOutcome::Failed)
      run.note = fmt::format("{}: {}", errorCodeName(step.failure->code), step.failure->message);
    runLog.line(run.outcome == StageOutcome::Failed ? "error" : "info",
                fmt::format("stage {} {} in {:.2f} s: {}", name, stageOutcomeName(run.outcome),
                            run.seconds, run.note));
    runLog.flush();
    report(1.0, run.note);
    return step;
  };
  auto keep = [&](StepResult step) {
    if (step.failure && !result.failure) result.failure = step.failure;
    result.stages.push_back(std::move(step.run));
  };
  auto runNow = [&](const Step& step) {
    keep(runStep(context, step.stage, step.key, step.run, true));
  };

  for (std::size_t k = 0; k < std::size(steps); ++k) {
    const Step& step = steps[k];
    if (step.stage == DesignStage::Parts && options.skipParts) {
      result.stages.push_back(StageRun{
          .stage = step.stage, .outcome = StageOutcome::NotRun, .note = "skipped (--skip-parts)"});
      runLog.line("info", "stage parts not run: --skip-parts");
      if (progress) progress(step.stage, 1.0, "skipped (--skip-parts)");
      continue;
    }
    if (result.failure) {
      result.stages.push_back(StageRun{.stage = step.stage, .outcome = StageOutcome::NotRun});
      continue;
    }
    if (step.stage == DesignStage::Workspace && k + 1 < std::size(steps) &&
        steps[k + 1].stage == DesignStage::Parts && !options.skipParts) {
      // The workspaces and the parts read params.json alone, not each other's outputs, so they
      // are made side by side: each leaves a core idle in its serial steps (the wrap, tree
      // builds, the hulls' triangulations). The parts stage keeps the progress bar; the
      // workspace stage reports its start and end. A failure of one does not stop the other;
      // the first in stage order is the run's failure.
      detail::StageContext workspaceContext{.options = options,
                                            .outDir = options.outDir,
                                            .scanSha256 = context.scanSha256,
                                            .build = context.build};
      std::optional<StepResult> workspaceStep;
      std::exception_ptr thrown;
      std::thread beside([&] {
        try {
          workspaceStep = runStep(workspaceContext, step.stage, step.key, step.run, false);
        } catch (...) {
          thrown = std::current_exception();
        }
      });
      std::optional<StepResult> partsStep;
      try {
        partsStep = runStep(context, steps[k + 1].stage, steps[k + 1].key, steps[k + 1].run, true);
      } catch (...) {
        beside.join();
        throw;
      }
      beside.join();
      if (thrown) std::rethrow_exception(thrown);
      keep(std::move(*workspaceStep));
      keep(std::move(*partsStep));
      ++k;
      continue;
    }
    runNow(step);
  }
  // The report is written after a failure too: it says what went wrong and shows what exists.
  result.figures = detail::readFigures(options.outDir);
  const std::optional<Error> failure = result.failure;
  result.failure.reset();
  keep(runStep(
      context, DesignStage::Report,
      [&](detail::StageContext& c) { return detail::reportKey(c, result); },
      [&](detail::StageContext& c) { return detail::runReportStage(c, result); }, true));
  if (!result.failure) result.report = options.outDir / detail::kReportFile;
  if (failure) result.failure = failure;
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  runLog.line(result.failure ? "error" : "info",
              result.failure ? fmt::format("design failed after {:.2f} s", result.seconds)
                             : fmt::format("design done in {:.2f} s", result.seconds));
  runLog.flush();
  return result;
}

}  // namespace exofit::pipeline
