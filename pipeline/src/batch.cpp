// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/batch.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "exofit/core/atomic_file.h"
#include "exofit/io/file_hash.h"
#include "exofit/pipeline/report_html.h"
#include "exofit/pipeline/version.h"
#include "file_text.h"

extern char** environ;

namespace exofit::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

std::string_view batchStatusName(BatchStatus status) {
  switch (status) {
    case BatchStatus::Ok:
      return "ok";
    case BatchStatus::Failed:
      return "failed";
    case BatchStatus::Skipped:
      return "skipped";
  }
  return "?";
}

namespace {

// Splits one CSV record (RFC 4180 quotes). Returns false on an unterminated quote.
bool splitCsv(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return !quoted;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::string safeName(const std::string& id) {
  std::string out;
  for (const char c : id)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  if (out.empty() || out == "." || out == "..") out = "subject";
  return out;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

Result<std::vector<BatchSubject>> readBatchManifest(const fs::path& manifest) {
  std::ifstream in(manifest);
  if (!in)
    return fail(ErrorCode::FileNotFound,
                fmt::format("{}: cannot open the manifest", manifest.string()));
  const fs::path base = manifest.parent_path();
  std::string line;
  std::vector<std::string> header, fields;
  int number = 0;
  std::vector<BatchSubject> subjects;
  std::set<std::string> ids;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    if (!splitCsv(line, fields))
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}:{}: unterminated quote", manifest.string(), number));
    for (auto& f : fields) f = trim(f);
    if (header.empty()) {
      header = fields;
      static const std::set<std::string> known{"subject", "scan",     "side", "units",
                                               "device",  "override", "mocap"};
      for (const auto& h : header)
        if (!known.contains(h))
          return fail(ErrorCode::MalformedFile,
                      fmt::format("{}:{}: unknown column '{}' (columns: subject, scan, side, "
                                  "units, device, override, mocap)",
                                  manifest.string(), number, h));
      if (std::find(header.begin(), header.end(), "scan") == header.end())
        return fail(ErrorCode::MalformedFile, fmt::format("{}:{}: the header has no 'scan' column",
                                                          manifest.string(), number));
      continue;
    }
    if (fields.size() > header.size())
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}:{}: {} fields, the header has {}", manifest.string(), number,
                              fields.size(), header.size()));
    BatchSubject s;
    s.line = number;
    auto path = [&base](const std::string& v) {
      return v.empty() ? fs::path() : (fs::path(v).is_absolute() ? fs::path(v) : base / v);
    };
    for (size_t i = 0; i < fields.size(); ++i) {
      const std::string& h = header[i];
      const std::string& v = fields[i];
      if (h == "subject") s.subject = v;
      if (h == "scan") s.scan = path(v);
      if (h == "side" && !v.empty()) s.side = v;
      if (h == "units" && !v.empty()) s.units = v;
      if (h == "device") s.device = path(v);
      if (h == "override") s.overrides = path(v);
      if (h == "mocap") s.mocap = path(v);
    }
    if (s.scan.empty())
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}:{}: empty scan path", manifest.string(), number));
    if (s.side != "auto" && s.side != "left" && s.side != "right")
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("{}:{}: side '{}' is not auto, left or right", manifest.string(),
                              number, s.side));
    if (s.units != "auto" && s.units != "mm" && s.units != "cm" && s.units != "dm" &&
        s.units != "m")
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("{}:{}: units '{}' is not auto, mm, cm, dm or m", manifest.string(),
                              number, s.units));
    if (s.subject.empty()) s.subject = s.scan.stem().string();
    if (!ids.insert(safeName(s.subject)).second)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("{}:{}: subject '{}' appears twice (give each row its own subject "
                              "id)",
                              manifest.string(), number, s.subject));
    subjects.push_back(std::move(s));
  }
  if (header.empty())
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: empty manifest (expected a header row: subject,scan,side,...)",
                            manifest.string()));
  return subjects;
}

namespace {

std::vector<std::string> designArguments(const BatchSubject& s, const fs::path& subjectDir,
                                         const BatchOptions& o) {
  std::vector<std::string> args{
      o.exofit.string(), "design",    s.scan.string(), "--out", subjectDir.string(),
      "--json",          "--quiet",   "--side",        s.side,  "--units",
      s.units,           "--subject", s.subject};
  if (!s.device.empty()) args.insert(args.end(), {"--device", s.device.string()});
  if (!s.overrides.empty()) args.insert(args.end(), {"--override", s.overrides.string()});
  if (!s.mocap.empty()) args.insert(args.end(), {"--mocap", s.mocap.string()});
  args.insert(args.end(), o.extraDesignArguments.begin(), o.extraDesignArguments.end());
  return args;
}

// What a finished subject's result depends on: its input files' bytes and the arguments.
std::string inputsDigest(const BatchSubject& s, const std::vector<std::string>& args) {
  std::string text = fmt::format("exofit {}\n", kVersion);
  for (size_t i = 1; i < args.size(); ++i) text += args[i] + "\n";
  for (const fs::path* p : {&s.scan, &s.device, &s.overrides, &s.mocap}) {
    if (p->empty()) continue;
    const auto sha = io::sha256File(*p);
    text += sha ? *sha : std::string("missing");
    text += "\n";
  }
  return io::sha256Hex(text);
}

std::string readText(const fs::path& path) {
  return detail::readFileText(path).value_or(std::string{});
}

struct Running {
  size_t index = 0;
  std::chrono::steady_clock::time_point started;
  fs::path dir;
  std::string digest;
};

Result<pid_t> spawn(const std::vector<std::string>& args, const fs::path& stdoutPath,
                    const fs::path& stderrPath) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdoutPath.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderrPath.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    return fail(ErrorCode::ProcessingFailed,
                fmt::format("cannot start {} ({})", args[0], std::strerror(rc)));
  return pid;
}

void writeSummaries(const fs::path& outDir, const std::vector<BatchOutcome>& outcomes) {
  std::string csv =
      "subject,status,exit_code,error_code,message,side,d1_mm,d2_mm,d3_mm,d4_mm,t_mm,"
      "landmark_status,p0,p1,human_volume_m3,device_volume_m3,part_count,gate_failures,"
      "fit_failures,landmarks_s,params_s,workspace_s,parts_s,report_s,total_s,report\n";
  ReportDocument index;
  index.title = "exofit batch";
  int ok = 0, failed = 0, skipped = 0;
  ReportTable table;
  table.header = {"subject", "status",        "P(0)",   "P(1)",
                  "parts",   "gate failures", "time s", "message"};
  ReportSection section{.id = "subjects", .heading = "Subjects"};
  for (const BatchOutcome& o : outcomes) {
    json doc = json::parse(o.summaryJson, nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) doc = json::object();
    const json f = doc.value("figures", json::object());
    std::map<std::string, double> stageSeconds;
    for (const json& s : doc.value("stages", json::array()))
      stageSeconds[s.value("stage", "")] = s.value("seconds", 0.0);
    const auto num = [&f](const char* k) { return f.contains(k) ? f[k].dump() : std::string(); };
    const json d = f.value("d_mm", json::array());
    const auto dAt = [&d](size_t i) { return i < d.size() ? d[i].dump() : std::string(); };
    const std::string reportRel =
        doc.value("report", "").empty()
            ? std::string()
            : fs::path(safeName(o.subject.subject)).append("report.html").generic_string();
    csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.2f},{:.2f},{:.2f},{:.2f},"
        "{:.2f},{:.2f},{}\n",
        csvField(o.subject.subject), batchStatusName(o.status), o.exitCode, o.errorCode,
        csvField(o.message), f.value("side", ""), dAt(0), dAt(1), dAt(2), dAt(3), num("t_mm"),
        f.value("landmark_status", ""), num("p0"), num("p1"), num("human_volume_m3"),
        num("device_volume_m3"), num("part_count"), num("gate_failures"), num("fit_failures"),
        stageSeconds["landmarks"], stageSeconds["params"], stageSeconds["workspace"],
        stageSeconds["parts"], stageSeconds["report"], o.seconds, reportRel);
    (o.status == BatchStatus::Ok ? ok : o.status == BatchStatus::Failed ? failed : skipped) += 1;
    table.rows.push_back({o.subject.subject, std::string(batchStatusName(o.status)),
                          f.contains("p0") ? fmt::format("{:.2f}", f["p0"].get<double>()) : "",
                          f.contains("p1") ? fmt::format("{:.2f}", f["p1"].get<double>()) : "",
                          num("part_count"), num("gate_failures"), fmt::format("{:.1f}", o.seconds),
                          o.message});
    table.rowStatus.push_back(o.status == BatchStatus::Failed ? 3 : 1);
    if (!reportRel.empty())
      section.links.push_back({.label = o.subject.subject + ": report", .href = reportRel});
  }
  section.tables.push_back(table);
  section.links.push_back({.label = "summary.csv", .href = "summary.csv"});
  index.statusText = fmt::format("{} subjects: {} designed, {} skipped (already done), {} failed",
                                 outcomes.size(), ok, skipped, failed);
  index.status = failed ? 2 : 1;
  index.sections.push_back(section);
  (void)writeFileAtomically(outDir / "summary.csv", csv);
  (void)writeFileAtomically(outDir / "index.html", reportHtml(index));
}

}  // namespace

Result<std::vector<BatchOutcome>> runBatch(const std::vector<BatchSubject>& subjects,
                                           const BatchOptions& options,
                                           const BatchProgress& progress) {
  BatchOptions o = options;
  if (o.exofit.empty()) {
    std::error_code ec;
    o.exofit = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return fail(ErrorCode::InvalidArgument, "cannot find the exofit binary to run");
  }
  if (o.jobs < 1) return fail(ErrorCode::InvalidArgument, "--jobs must be at least 1");
  std::error_code ec;
  fs::create_directories(o.outDir, ec);
  if (ec)
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot create ({})", o.outDir.string(), ec.message()));

  std::vector<BatchOutcome> outcomes(subjects.size());
  std::vector<size_t> order;  // completion order, for progress
  std::map<pid_t, Running> running;
  size_t next = 0;
  int done = 0;
  const int total = static_cast<int>(subjects.size());
  auto finish = [&](size_t i) {
    ++done;
    if (progress) progress(outcomes[i], done, total);
  };
  while (next < subjects.size() || !running.empty()) {
    while (next < subjects.size() && static_cast<int>(running.size()) < o.jobs) {
      const size_t i = next++;
      const BatchSubject& s = subjects[i];
      outcomes[i].subject = s;
      const fs::path dir = o.outDir / safeName(s.subject);
      const auto args = designArguments(s, dir, o);
      const std::string digest = inputsDigest(s, args);
      const fs::path marker = dir / "batch.json";
      if (o.resume && fs::exists(marker)) {
        const json m = json::parse(readText(marker), nullptr, false);
        if (!m.is_discarded() && m.value("inputs", "") == digest && m.value("status", "") == "ok") {
          outcomes[i].status = BatchStatus::Skipped;
          outcomes[i].summaryJson = m.value("design", json::object()).dump();
          outcomes[i].seconds = 0.0;
          finish(i);
          continue;
        }
      }
      fs::create_directories(dir, ec);
      auto pid = spawn(args, dir / "design.out.json", dir / "design.err.txt");
      if (!pid) {
        outcomes[i].status = BatchStatus::Failed;
        outcomes[i].message = pid.error().message;
        outcomes[i].errorCode = std::string(errorCodeName(pid.error().code));
        finish(i);
        continue;
      }
      running[*pid] = Running{i, std::chrono::steady_clock::now(), dir, digest};
    }
    if (running.empty()) continue;
    int wstatus = 0;
    const pid_t pid = ::waitpid(-1, &wstatus, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    BatchOutcome& out = outcomes[r.index];
    out.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - r.started).count();
    out.summaryJson = readText(r.dir / "design.out.json");
    const json doc = json::parse(out.summaryJson, nullptr, false);
    if (WIFEXITED(wstatus)) {
      out.exitCode = WEXITSTATUS(wstatus);
    } else {
      out.exitCode = 128 + (WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0);
    }
    if (out.exitCode == 0 && !doc.is_discarded() && doc.value("status", "") == "ok") {
      out.status = BatchStatus::Ok;
      const json marker = {{"inputs", r.digest}, {"status", "ok"}, {"design", doc}};
      (void)writeFileAtomically(r.dir / "batch.json", marker.dump(1) + "\n");
    } else {
      out.status = BatchStatus::Failed;
      if (!doc.is_discarded() && doc.contains("error")) {
        out.errorCode = doc["error"].value("code", "");
        out.message = doc["error"].value("message", "");
      } else {
        std::string err = readText(r.dir / "design.err.txt");
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        const auto lastLine = err.rfind('\n');
        out.message = lastLine == std::string::npos ? err : err.substr(lastLine + 1);
        if (out.message.empty())
          out.message = fmt::format("exofit design ended with status {}", out.exitCode);
      }
      std::error_code rm;
      fs::remove(r.dir / "batch.json", rm);
    }
    finish(r.index);
  }
  writeSummaries(o.outDir, outcomes);
  return outcomes;
}

}  // namespace exofit::pipeline
