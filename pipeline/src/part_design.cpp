// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/part_design.h"

#include <fmt/format.h>

#include <system_error>

#include "exofit/io/mesh_io.h"
#include "exofit/io/parts_json.h"
#include "exofit/io/threemf_assembly.h"

namespace exofit::pipeline {

namespace fs = std::filesystem;

Result<cadgen::PartSet> designParts(const Mesh& scanMm, const cadgen::PartLayout& layout,
                                    const PartDesignOptions& o, const ProgressCallback& progress) {
  if (progress) progress("skin", 0.0);
  Result<cadgen::SkinSurface> skin = cadgen::buildSkinSurface(scanMm, o.skin);
  if (!skin) return std::unexpected(skin.error());
  if (progress) progress("skin", 1.0);
  return cadgen::generateParts(*skin, layout, o.cadgen, progress);
}

Result<cadgen::PartSet> designParts(const Mesh& scanMm, const SubjectParameters& parameters,
                                    const PartDesignOptions& o, const ProgressCallback& progress) {
  Result<cadgen::PartLayout> layout = cadgen::layoutFromParameters(parameters);
  if (!layout) return std::unexpected(layout.error());
  return designParts(scanMm, *layout, o, progress);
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
  std::vector<io::AssemblyPart> assembly;
  for (std::size_t i = 0; i < set.parts.size(); ++i) {
    cadgen::GeneratedPart& part = set.parts[i];
    PartRecord& record = set.manifest.parts[i];
    record.file.clear();
    const fs::path stl = fs::path("parts") / (record.name + ".stl");
    const fs::path rejected = dir / "rejected" / (record.name + ".stl");
    if (!record.gate.passed()) {
      // Never written as a final file; kept under rejected/ so the cause can be looked at
      // (`exofit check rejected/NAME.stl` names where), and a stale printable file is removed.
      fs::remove(dir / stl, ec);
      fs::create_directories(rejected.parent_path(), ec);
      if (Status s = io::writeMesh(rejected, part.mesh); !s) return s;
      continue;
    }
    fs::remove(rejected, ec);
    if (Status s = io::writeMesh(dir / stl, part.mesh); !s) return s;
    record.file = stl.generic_string();
    part.record.file = record.file;
    if (part.gapMap) {
      if (Status s = io::writeMesh(dir / "parts" / (record.name + "_gap.ply"), *part.gapMap); !s)
        return s;
    }
    assembly.push_back({record.name, &part.mesh, Rigid3::Identity()});
  }
  if (!assembly.empty())
    if (Status s = io::writeAssembly3mf(dir / "assembly.3mf", assembly); !s) return s;
  return io::writePartsJson(dir / "parts.json", set.manifest);
}

Result<cadgen::PartSet> designAndWriteParts(const Mesh& scanMm, const SubjectParameters& parameters,
                                            const fs::path& dir, const PartDesignOptions& o,
                                            const ProgressCallback& progress) {
  Result<cadgen::PartSet> set = designParts(scanMm, parameters, o, progress);
  if (!set) return set;
  if (Status s = writePartSet(dir, *set); !s) return std::unexpected(s.error());
  return set;
}

}  // namespace exofit::pipeline
