// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_runner.h"

#include <fcntl.h>
#include <grp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "test_files.h"

namespace exofit::test {

namespace {

CliResult run(const std::vector<std::string>& args, bool asNobody, bool& dropped) {
  TempDir dir("exofit_cli_run");
  const std::string outPath = (dir / "stdout").string(), errPath = (dir / "stderr").string();
  const int outFd = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int errFd = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  std::vector<std::string> all{EXOFIT_CLI_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  dropped = true;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(outFd, STDOUT_FILENO);
    ::dup2(errFd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    ::dup2(devnull, STDIN_FILENO);
    if (asNobody && (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0))
      ::_exit(254);
    ::execv(argv[0], argv.data());
    ::_exit(255);
  }
  ::close(outFd);
  ::close(errFd);
  CliResult result;
  int status = 0;
  if (pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status))
    result.exitCode = WEXITSTATUS(status);
  if (asNobody && result.exitCode == 254) dropped = false;
  result.out = readBytes(outPath);
  result.err = readBytes(errPath);
  return result;
}

}  // namespace

CliResult runCli(const std::vector<std::string>& args) {
  bool dropped = true;
  return run(args, false, dropped);
}

std::optional<CliResult> runCliAsNobody(const std::vector<std::string>& args) {
  bool dropped = true;
  CliResult r = run(args, true, dropped);
  if (!dropped) return std::nullopt;
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

nlohmann::json parseJson(const std::string& text) {
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
}

}  // namespace exofit::test
