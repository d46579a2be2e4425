// SPDX-License-Identifier: GPL-3.0-or-later
// exofit batch: `exofit design` over a cohort listed in a CSV manifest, several subjects at
// once, each in its own process (a subject that fails or crashes cannot take the others down),
// resumable (subjects already done with the same inputs are skipped), with summary.csv and an
// index.html linking every report.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "exofit/core/error.h"

namespace exofit::pipeline {

// One row of the manifest. Columns (header row required, any order; only `scan` is required):
// subject, scan, side, units, device, override, mocap. Relative paths are relative to the
// manifest's folder. An empty subject becomes the scan's file stem.
struct BatchSubject {
  std::string subject = {};
  std::filesystem::path scan = {};
  std::string side = "auto";
  std::string units = "auto";
  std::filesystem::path device = {};
  std::filesystem::path overrides = {};
  std::filesystem::path mocap = {};
  int line = 0;  // manifest line, for messages
};

// Parses a manifest. Errors: FileNotFound, MalformedFile (no header, no scan column, a row with
// more fields than the header, an unterminated quote), InvalidArgument (duplicate subject ids,
// a side or unit that is not one of the allowed words), naming the line.
Result<std::vector<BatchSubject>> readBatchManifest(const std::filesystem::path& manifest);

enum class BatchStatus { Ok, Failed, Skipped };
std::string_view batchStatusName(BatchStatus status);  // "ok", "failed", "skipped"

// What happened to one subject.
struct BatchOutcome {
  BatchSubject subject = {};
  BatchStatus status = BatchStatus::Failed;
  int exitCode = 0;
  std::string errorCode = {};  // the design error's code name, when failed
  std::string message = {};    // the error line, when failed
  double seconds = 0.0;
  std::string summaryJson = {};  // the `exofit design --json` document of the run (or of the run
                                 // that a skip relies on)
};

struct BatchOptions {
  std::filesystem::path exofit = {};  // the exofit binary to run (default: this process's own)
  std::filesystem::path outDir = {};  // one folder per subject inside, plus summary.csv, index.html
  int jobs = 1;                       // subjects run at once
  bool resume = true;                 // skip subjects already done with the same inputs
  std::vector<std::string> extraDesignArguments = {};  // passed to every `exofit design`
};

// Called when a subject finishes (in completion order).
using BatchProgress = std::function<void(const BatchOutcome& outcome, int done, int total)>;

// Runs the cohort and writes summary.csv and index.html. Failing subjects are reported, not
// fatal. Errors (the batch could not start): InvalidArgument, OutputWriteFailed.
Result<std::vector<BatchOutcome>> runBatch(const std::vector<BatchSubject>& subjects,
                                           const BatchOptions& options,
                                           const BatchProgress& progress = {});

}  // namespace exofit::pipeline
