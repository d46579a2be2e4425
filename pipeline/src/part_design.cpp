// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/part_design.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <memory>
#include <system_error>
#include <thread>

#include "exofit/io/mesh_io.h"
#include "exofit/io/parts_json.h"
#include "exofit/io/threemf_assembly.h"
#include "exofit/pipeline/stage_cache.h"
#include "skin_cache.h"

namespace exofit::pipeline {

namespace fs = std::filesystem;

namespace {

std::string closureName(cadgen::SkinClosure c) {
  switch (c) {
    case cadgen::SkinClosure::FillHoles:
      return "fill";
    case cadgen::SkinClosure::FillFirst:
      return "fill-first";
    case cadgen::SkinClosure::AlphaWrap:
      return "wrap";
    case cadgen::SkinClosure::Auto:
      break;
  }
  return "auto";
}

// The skin's cache key: the scan and every closure option.
std::string skinKey(const std::string& scanKey, const cadgen::SkinSurfaceOptions& o) {
  StageKey key("skin");
  key.add("scan", scanKey).add("closure", closureName(o.closure));
  key.add("fair_rim_max_mm", fmt::format("{}", o.fairRimMaxMm));
  key.add("alpha_radius_mm", fmt::format("{}", o.alphaRadiusMm));
  key.add("wrap_offset_mm", fmt::format("{}", o.wrapOffsetMm));
  key.add("min_piece_area_fraction", fmt::format("{}", o.minPieceAreaFraction));
  key.add("deviation_samples", fmt::format("{}", o.deviationSamples));
  return key.digest();
}

fs::path nodesFile(const PartDesignOptions& o, const cadgen::SkinSurfaceOptions& so) {
  return o.skinCacheDir / fmt::format("skin-{}.nodes.bin", closureName(so.closure));
}

// The closed skin: read back from the cache when it holds this scan and these options, else
// made and stored; with the skin distances at lattice nodes that earlier runs' parts needed.
Result<cadgen::SkinSurface> closedSkin(const Mesh& scanMm, const cadgen::SkinSurfaceOptions& so,
                                       const PartDesignOptions& o, const ProgressCallback& progress,
                                       PartDesignNotes& notes) {
  const bool cached = !o.skinCacheDir.empty();
  const fs::path file = o.skinCacheDir / fmt::format("skin-{}.bin", closureName(so.closure));
  const std::string key = cached ? skinKey(o.scanKey, so) : std::string{};
  if (cached) {
    // The node file (0.8-1 s for a body's 4 M values) is read into a store of its own on a
    // second thread while the skin is read and its tree built; the store then joins the skin.
    cadgen::SkinNodeStore nodes;
    long long nodesRead = 0;
    std::jthread nodeReader([&] {
      try {
        nodesRead = detail::readNodeCache(nodesFile(o, so), key, nodes);
      } catch (...) {  // out of memory part way: the values read are right, the rest recomputed
        nodesRead = 0;
      }
    });
    std::optional<cadgen::SkinSurface> skin = detail::readSkinCache(file, key);
    nodeReader.join();
    if (skin) {
      ++notes.skinsRead;
      skin->nodes().swap(nodes);
      notes.nodesRead += nodesRead;
      return std::move(*skin);
    }
  }
  if (progress) progress("skin", 0.0);
  Result<cadgen::SkinSurface> skin = cadgen::buildSkinSurface(scanMm, so);
  if (!skin) return skin;
  ++notes.skinsClosed;
  if (cached)
    if (Status s = detail::writeSkinCache(file, key, *skin); !s) return std::unexpected(s.error());
  if (progress) progress("skin", 1.0);
  return skin;
}

// The node distances the parts on a skin needed, read back and new, kept for the next run: each
// file (27 MB, 0.2 s on subject_a) is written on a thread of its own, beside the part files.
class NodeWrites {
 public:
  void start(std::shared_ptr<const cadgen::SkinSurface> skin, const cadgen::SkinSurfaceOptions& so,
             const PartDesignOptions& o, PartDesignNotes& notes) {
    notes.nodesComputed += skin->nodes().storedSince();
    if (o.skinCacheDir.empty() || skin->nodes().storedSince() == 0) return;
    auto job = std::make_unique<Job>();
    Status* status = &job->status;
    job->thread = std::jthread(
        [skin = std::move(skin), status, file = nodesFile(o, so), key = skinKey(o.scanKey, so)] {
          try {
            *status = detail::writeNodeCache(file, key, skin->nodes());
          } catch (const std::exception& e) {
            *status =
                fail(ErrorCode::OutputWriteFailed, fmt::format("{}: {}", file.string(), e.what()));
          }
        });
    jobs_.push_back(std::move(job));
  }
  // Waits for every file; the first error.
  Status finish() {
    Status first;
    for (const std::unique_ptr<Job>& job : jobs_) {
      if (job->thread.joinable()) job->thread.join();
      if (first && !job->status) first = job->status;
    }
    jobs_.clear();
    return first;
  }

 private:
  struct Job {
    Status status;
    std::jthread thread;  // declared last: joined before `status` goes
  };
  std::vector<std::unique_ptr<Job>> jobs_;
};

// The part set on `skin`, with the parts kept beside it when there is a cache.
Result<cadgen::PartSet> partsOn(const cadgen::SkinSurface& skin,
                                const cadgen::SkinSurfaceOptions& so,
                                const cadgen::PartLayout& layout, const PartDesignOptions& o,
                                const ProgressCallback& progress, PartDesignNotes& notes) {
  if (o.skinCacheDir.empty()) return cadgen::generateParts(skin, layout, o.cadgen, progress);
  detail::PartCacheFolder memo(o.skinCacheDir / fmt::format("parts-{}", closureName(so.closure)),
                               skinKey(o.scanKey, so));
  Result<cadgen::PartSet> set = cadgen::generateParts(skin, layout, o.cadgen, progress, &memo);
  notes.partsReused += int(memo.reused().size());
  notes.partsBuilt += int(memo.built().size());
  // In the set's order, not the order the threads happened to ask in.
  std::vector<std::string> built = memo.built();
  const std::vector<std::string>& order = cadgen::serialPartNames();
  const auto rank = [&](const std::string& name) {
    return std::find(order.begin(), order.end(), name) - order.begin();
  };
  std::ranges::stable_sort(built, {}, rank);
  notes.builtNames.insert(notes.builtNames.end(), built.begin(), built.end());
  return set;
}

std::string failedNames(const PartsManifest& m) {
  std::vector<std::string> names;
  for (const std::string& f : m.failures) {
    std::string name = f.substr(0, f.find(':'));
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

// designParts, leaving the node files to `writes`.
Result<cadgen::PartSet> designPartsWith(const Mesh& scanMm, const cadgen::PartLayout& layout,
                                        const PartDesignOptions& o,
                                        const ProgressCallback& progress, PartDesignNotes* notesOut,
                                        NodeWrites& writes) {
  PartDesignNotes notes;
  Result<cadgen::SkinSurface> closed = closedSkin(scanMm, o.skin, o, progress, notes);
  if (!closed) return std::unexpected(closed.error());
  const auto skin = std::make_shared<const cadgen::SkinSurface>(std::move(*closed));
  Result<cadgen::PartSet> set = partsOn(*skin, o.skin, layout, o, progress, notes);
  if (set) writes.start(skin, o.skin, o, notes);
  // A filled scan is the scan itself wherever it had skin and is closed in seconds; the wrap
  // takes about a minute but rounds every crease and lid below its 2.5 mm radius. Where the
  // filled scan leaves a part failing (a patch's crease under a band), the whole set is built
  // again on the wrap, so that every part of the set sits on the same skin.
  const bool filled = skin->report().method.starts_with("holes filled");
  const bool mayWrap = o.skin.closure == cadgen::SkinClosure::Auto ||
                       o.skin.closure == cadgen::SkinClosure::FillFirst;
  if (set && mayWrap && filled && !allPartsPassed(set->manifest)) {
    cadgen::SkinSurfaceOptions wrapOptions = o.skin;
    wrapOptions.closure = cadgen::SkinClosure::AlphaWrap;
    Result<cadgen::SkinSurface> closedWrap = closedSkin(scanMm, wrapOptions, o, progress, notes);
    if (!closedWrap) return std::unexpected(closedWrap.error());
    const auto wrapped = std::make_shared<const cadgen::SkinSurface>(std::move(*closedWrap));
    Result<cadgen::PartSet> again = partsOn(*wrapped, wrapOptions, layout, o, progress, notes);
    if (!again) return std::unexpected(again.error());
    writes.start(wrapped, wrapOptions, o, notes);
    const std::string onFilled =
        fmt::format("on the filled scan ({}) {} part{} failed ({})", skin->report().method,
                    set->manifest.failures.size(), set->manifest.failures.size() == 1 ? "" : "s",
                    failedNames(set->manifest));
    if (again->manifest.failures.size() <= set->manifest.failures.size()) {
      again->manifest.skinMethod += "; " + onFilled + ", so every part was built on the wrap";
      set = std::move(again);
    } else {
      set->manifest.skinMethod +=
          fmt::format("; kept: {}, and on the {} more failed ({})", onFilled,
                      again->manifest.skinMethod, failedNames(again->manifest));
    }
  }
  if (notesOut) *notesOut = notes;
  return set;
}

}  // namespace

Result<cadgen::PartSet> designParts(const Mesh& scanMm, const cadgen::PartLayout& layout,
                                    const PartDesignOptions& o, const ProgressCallback& progress,
                                    PartDesignNotes* notes) {
  NodeWrites writes;
  Result<cadgen::PartSet> set = designPartsWith(scanMm, layout, o, progress, notes, writes);
  if (Status s = writes.finish(); !s && set) return std::unexpected(s.error());
  return set;
}

Result<cadgen::PartSet> designParts(const Mesh& scanMm, const SubjectParameters& parameters,
                                    const PartDesignOptions& o, const ProgressCallback& progress,
                                    PartDesignNotes* notes) {
  Result<cadgen::PartLayout> layout = cadgen::layoutFromParameters(parameters);
  if (!layout) return std::unexpected(layout.error());
  return designParts(scanMm, *layout, o, progress, notes);
}

bool allPartsPassed(const PartsManifest& m) {
  if (!m.failures.empty()) return false;
  for (const PartRecord& p : m.parts)
    if (!p.gate.passed() || (p.fit && !p.fit->passed)) return false;
  return true;
}

Status writePartSet(const fs::path& dir, cadgen::PartSet& set) {
  std::error_code ec;
  fs::create_directories(dir / "parts", ec);
  if (ec)
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot create the output folder ({})", (dir / "parts").string(),
                            ec.message()));
  // The assembly holds every part through the gate; it is written (about half a second for
  // nine parts) on a second thread while the part files are.
  std::vector<io::AssemblyPart> assembly;
  for (std::size_t i = 0; i < set.parts.size(); ++i)
    if (set.manifest.parts[i].gate.passed())
      assembly.push_back({set.manifest.parts[i].name, &set.parts[i].mesh, Rigid3::Identity()});
  Status assemblyWritten;
  {
    std::jthread assemblyWriter;
    if (!assembly.empty())
      assemblyWriter = std::jthread([&] {
        try {
          assemblyWritten = io::writeAssembly3mf(dir / "assembly.3mf", assembly);
        } catch (const std::exception& e) {
          assemblyWritten = fail(ErrorCode::OutputWriteFailed,
                                 fmt::format("{}: {}", (dir / "assembly.3mf").string(), e.what()));
        }
      });
    for (std::size_t i = 0; i < set.parts.size(); ++i) {
      const cadgen::GeneratedPart& part = set.parts[i];
      PartRecord& record = set.manifest.parts[i];
      record.file.clear();
      const fs::path stl = fs::path("parts") / (record.name + ".stl");
      const fs::path rejected = dir / "rejected" / (record.name + ".stl");
      if (!record.gate.passed()) {
        // Never written as a final file; kept under rejected/ so the cause can be looked at
        // (`exofit check rejected/NAME.stl` names where), and a stale printable file is
        // removed.
        fs::remove(dir / stl, ec);
        fs::create_directories(rejected.parent_path(), ec);
        if (Status s = io::writeMesh(rejected, part.mesh); !s) return s;
        continue;
      }
      fs::remove(rejected, ec);
      if (Status s = io::writeMesh(dir / stl, part.mesh); !s) return s;
      record.file = stl.generic_string();
      set.parts[i].record.file = record.file;
      if (part.gapMap) {
        if (Status s = io::writeMesh(dir / "parts" / (record.name + "_gap.ply"), *part.gapMap); !s)
          return s;
      }
    }
  }  // the assembly's writer has finished here
  if (!assemblyWritten) return assemblyWritten;
  return io::writePartsJson(dir / "parts.json", set.manifest);
}

Result<cadgen::PartSet> designAndWriteParts(const Mesh& scanMm, const SubjectParameters& parameters,
                                            const fs::path& dir, const PartDesignOptions& o,
                                            const ProgressCallback& progress,
                                            PartDesignNotes* notes) {
  Result<cadgen::PartLayout> layout = cadgen::layoutFromParameters(parameters);
  if (!layout) return std::unexpected(layout.error());
  NodeWrites writes;  // the node files are written while the part files are
  Result<cadgen::PartSet> set = designPartsWith(scanMm, *layout, o, progress, notes, writes);
  Status written = set ? writePartSet(dir, *set) : Status{};
  Status nodes = writes.finish();
  if (!set) return set;
  if (!written) return std::unexpected(written.error());
  if (!nodes) return std::unexpected(nodes.error());
  return set;
}

}  // namespace exofit::pipeline
