// SPDX-License-Identifier: GPL-3.0-or-later
// Design stage 4: the printable parts (issue 7) from the scan and params.json, in the scan's
// frame, mm: parts/NAME.stl, assembly.3mf, parts.json (pipeline/part_design.h).
#include <fmt/format.h>

#include <algorithm>

#include "design_stages.h"
#include "exofit/io/params_json.h"
#include "exofit/pipeline/part_design.h"
#include "exofit/pipeline/version.h"

namespace exofit::pipeline::detail {

namespace fs = std::filesystem;

Result<StageKey> partsKey(StageContext& c) {
  StageKey key("parts");
  key.add("exofit", c.build).add("scan", c.scanSha256);
  key.add("units", c.options.units ? unitName(*c.options.units) : "auto");
  if (Status s = key.addFile("params", c.outDir / kParamsFile); !s)
    return std::unexpected(s.error());
  key.add("voxel_mm", fmt::format("{}", c.options.partVoxelMm));
  key.add("shoulder", c.options.shoulder == ShoulderChoice::Scissors ? "scissors" : "serial");
  key.add("skin", c.options.skin == SkinChoice::FillFirst ? "fill-first" : "auto");
  return key;
}

namespace {

// Which parts were taken whole from the cache and which were built.
std::string reuseNote(const PartDesignNotes& n) {
  if (n.partsReused == 0) return fmt::format("{} parts built", n.partsBuilt);
  std::string built;
  for (const std::string& name : n.builtNames) built += (built.empty() ? "" : ", ") + name;
  return fmt::format("{} part{} taken from .cache (what {} made from is unchanged), {} built{}",
                     n.partsReused, n.partsReused == 1 ? "" : "s",
                     n.partsReused == 1 ? "it is" : "they are", n.partsBuilt,
                     built.empty() ? "" : " (" + built + ")");
}

}  // namespace

Result<StageOutput> runPartsStage(StageContext& c) {
  auto params = io::readParams(c.outDir / kParamsFile);
  if (!params) return std::unexpected(params.error());
  auto scan = c.scanMm();
  if (!scan) return std::unexpected(scan.error());
  PartDesignOptions options;
  options.cadgen.voxelMm = c.options.partVoxelMm;
  options.cadgen.shoulder = c.options.shoulder == ShoulderChoice::Scissors
                                ? cadgen::ShoulderKind::Scissors
                                : cadgen::ShoulderKind::Serial;
  // The closed skin depends on the scan alone, not on the landmarks: a re-run after an
  // override reads it back (bit-identical) instead of closing the scan again.
  options.skin.closure = c.options.skin == SkinChoice::FillFirst ? cadgen::SkinClosure::FillFirst
                                                                 : cadgen::SkinClosure::Auto;
  options.skinCacheDir = c.outDir / ".cache";
  options.scanKey = fmt::format("{} {} {}", c.build, c.scanSha256,
                                c.options.units ? unitName(*c.options.units) : "auto");
  std::error_code ec;
  if (!c.options.useCache) {
    // Every closed skin kept so far and the parts built on them (designParts names them
    // skin-*.bin and parts-*/).
    std::vector<fs::path> kept;
    for (auto it = fs::directory_iterator(options.skinCacheDir, ec);
         !ec && it != fs::directory_iterator(); it.increment(ec))
      if (const std::string name = it->path().filename().string();
          (name.starts_with("skin-") && name.ends_with(".bin")) || name.starts_with("parts-"))
        kept.push_back(it->path());
    for (const fs::path& p : kept) fs::remove_all(p, ec);
  }
  // A re-run must not leave parts of an earlier design beside the new ones.
  fs::remove_all(c.outDir / kPartsDir, ec);
  PartDesignNotes notes;
  auto set = designAndWriteParts(**scan, *params, c.outDir, options, c.progress, &notes);
  if (!set) return std::unexpected(set.error());
  StageOutput out;
  for (auto it = fs::recursive_directory_iterator(c.outDir / kPartsDir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file()) out.outputs.push_back(it->path().lexically_relative(c.outDir));
  std::sort(out.outputs.begin(), out.outputs.end());
  for (const char* file : {kAssemblyFile, kPartsFile})
    if (fs::exists(c.outDir / file)) out.outputs.emplace_back(file);
  std::vector<std::string> failedNames;
  std::string firstCause;
  for (const PartRecord& r : set->manifest.parts) {
    const bool gateOk = r.gate.passed(), fitOk = !r.fit || r.fit->passed;
    if (gateOk && fitOk) continue;
    failedNames.push_back(r.name);
    if (firstCause.empty()) {
      const GateCheck* check = r.gate.firstFailure();
      firstCause = check ? fmt::format("{}: {}", r.name, check->detail)
                         : fmt::format("{}: skin gap outside the tolerance", r.name);
    }
  }
  // Findings on parts that were written (a band off its limb's centre, FIT notes): named apart
  // from the refused parts, which are not written.
  std::vector<std::string> flagged;
  for (const std::string& f : set->manifest.failures) {
    const std::string name = f.substr(0, f.find(':'));
    if (std::find(failedNames.begin(), failedNames.end(), name) == failedNames.end())
      flagged.push_back(f);
  }
  if (!failedNames.empty() || !flagged.empty()) {
    std::string names;
    for (const std::string& n : failedNames) names += (names.empty() ? "" : ", ") + n;
    std::string message =
        failedNames.empty()
            ? fmt::format("all {} parts passed the print gate and were written",
                          set->manifest.parts.size())
            : fmt::format(
                  "{} of {} parts failed the print gate or the skin fit and were not "
                  "written as printable files ({}); first cause, {}",
                  failedNames.size(), set->manifest.parts.size(), names, firstCause);
    if (!flagged.empty())
      message += fmt::format("; {} written part{} {} not fit the body: {}", flagged.size(),
                             flagged.size() == 1 ? "" : "s", flagged.size() == 1 ? "does" : "do",
                             flagged.front());
    return fail(ErrorCode::PartFailedGate,
                message + "; parts.json and report.html give every cause; " + reuseNote(notes));
  }
  out.note = fmt::format(
      "{} parts, every one through the print gate; skin: {}{}; {}; skin distances at {} "
      "lattice nodes read from .cache, {} computed",
      set->manifest.parts.size(), set->manifest.skinMethod,
      notes.skinsRead > 0 && notes.skinsClosed == 0 ? " (read from .cache, not closed again)" : "",
      reuseNote(notes), notes.nodesRead, notes.nodesComputed);
  return out;
}

}  // namespace exofit::pipeline::detail
