// SPDX-License-Identifier: GPL-3.0-or-later
// The CAD stage as a library call (issue 7), for `exofit cadgen` and the `exofit design`
// pipeline: from a body mesh and the subject's parameters to gated, fit-checked parts, and
// the writing of parts/NAME.stl, assembly.3mf and parts.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/core/subject_parameters.h"

namespace exofit::pipeline {

struct PartDesignOptions {
  cadgen::SkinSurfaceOptions skin = {};  // how the scan is closed into a skin (fill or wrap)
  cadgen::CadgenOptions cadgen = {};     // g, w, voxel, bearing, material, shoulder kind, sizes
  // When set, each closed skin is kept in this folder between runs (exofit design: DIR/.cache)
  // under a key made of `scanKey` (what the scan is: its digest, unit, the exofit build) and
  // the closure options, and read back bit-identical when the key matches; so are the skin's
  // distances at lattice nodes and every part built on it (cadgen::PartMemo), each part under
  // its recipe, so that a re-run builds only the parts whose inputs changed.
  std::filesystem::path skinCacheDir = {};
  std::string scanKey = {};
};

// What designParts did on the way (for the log and the stage's note).
struct PartDesignNotes {
  // skinsRead + skinsClosed is 2 when the parts were built twice, on the filled scan and on
  // the wrap (manifest.skinMethod says which set was kept).
  int skinsRead = 0;    // closed skins read back from skinCacheDir
  int skinsClosed = 0;  // closed skins made from the scan
  // Skin distances at lattice nodes read back from skinCacheDir, and asked of the skin.
  long long nodesRead = 0;
  long long nodesComputed = 0;
  // Parts taken whole from skinCacheDir (their recipe unchanged since they were built there),
  // and parts built.
  int partsReused = 0;
  int partsBuilt = 0;
  std::vector<std::string> builtNames = {};  // in the order of the part set
};

// Closes `scanMm` (mm, any frame: the parameters' source frame) into a skin and builds, gates
// and fit-checks every part where `layout` puts it. Parts that fail keep their report and are
// listed in manifest.failures. With the Auto or FillFirst closure, a skin made by filling the
// scan's holes that leaves any part failing its gate or fit is replaced by the alpha wrap and
// every part is built again on it (one skin for the whole set, so the parts still meet); the set
// with fewer failures is kept and manifest.skinMethod says so (docs/cadgen.md, "The skin"). Errors:
// those of buildSkinSurface and generateParts.
Result<cadgen::PartSet> designParts(const Mesh& scanMm, const cadgen::PartLayout& layout,
                                    const PartDesignOptions& options = {},
                                    const ProgressCallback& progress = {},
                                    PartDesignNotes* notes = nullptr);

// The same from params.json's parameters (cadgen::layoutFromParameters). Errors: as above and
// InvalidParameters from the layout.
Result<cadgen::PartSet> designParts(const Mesh& scanMm, const SubjectParameters& parameters,
                                    const PartDesignOptions& options = {},
                                    const ProgressCallback& progress = {},
                                    PartDesignNotes* notes = nullptr);

// Writes `set` under `dir` (created if missing): parts/NAME.stl (binary, mm) for every part
// that passed its gate, parts/NAME_gap.ply gap maps, assembly.3mf (every written part in place,
// unit mm) and parts.json; fills each record's file field. A part that failed its gate is not
// written as a final file; it stays in parts.json with its cause. Errors: OutputWriteFailed.
Status writePartSet(const std::filesystem::path& dir, cadgen::PartSet& set);

// True when every part passed its gate and its fit check and nothing failed to build.
bool allPartsPassed(const PartsManifest& manifest);

// designParts then writePartSet: the whole CAD stage of `exofit design`. The returned set holds
// the meshes, names, gate and fit results; check allPartsPassed(set.manifest).
Result<cadgen::PartSet> designAndWriteParts(const Mesh& scanMm, const SubjectParameters& parameters,
                                            const std::filesystem::path& dir,
                                            const PartDesignOptions& options = {},
                                            const ProgressCallback& progress = {},
                                            PartDesignNotes* notes = nullptr);

}  // namespace exofit::pipeline
