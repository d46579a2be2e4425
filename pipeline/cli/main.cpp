// SPDX-License-Identifier: GPL-3.0-or-later
// exofit: from a 3D body scan to a personalised, printable upper-limb exoskeleton.
#include <cstdio>
#include <exception>

#include "cli_support.h"
#include "commands.h"
#include "exofit/pipeline/version.h"

int main(int argc, char** argv) {
  using namespace exofit;
  CLI::App app{
      "exofit: from a 3D body scan to a personalised, printable upper-limb exoskeleton.\n"
      "Run 'exofit COMMAND --help' for the options of a command.",
      "exofit"};
  app.set_version_flag("--version", std::string("exofit ") + std::string(pipeline::kVersion));
  app.require_subcommand(1);
  app.footer(
      "Lengths are millimetres and angles degrees in every file and option.\n"
      "Exit codes: 0 ok, 2 bad usage, 3 bad input, 4 processing failed.\n"
      "Docs: docs/cli.md");
  cli::CommandRunner runner;
  for (cli::CommandRegistrar add :
       {&cli::addInspectCommand, &cli::addDesignCommand, &cli::addBatchCommand,
        &cli::addLandmarksCommand, &cli::addMannequinCommand, &cli::addSimulateScanCommand,
        &cli::addMocapCommand, &cli::addVolumeCommand, &cli::addFitCommand,
        &cli::addSubjectCommand, &cli::addParamsCommand, &cli::addFkCommand,
        &cli::addSsmCommand, &cli::addWorkspaceCommand, &cli::addCheckCommand,
        &cli::addCadgenCommand})
    add(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  if (!runner) return kExitUsage;
  try {
    return runner();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "exofit: error: out of memory\n");
    return kExitProcessing;
  } catch (const std::exception& e) {
    // Libraries may still throw; a clear line beats an abort.
    std::fprintf(stderr, "exofit: error: internal failure: %s\n", e.what());
    return kExitProcessing;
  }
}
