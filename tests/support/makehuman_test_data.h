// SPDX-License-Identifier: GPL-3.0-or-later
// Test access to the shared MakeHuman data (../shared/data): the asset folder, loaded once per
// test executable, and the posed samples with a minimal binary-PLY reader of their own.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/mesh.h"
#include "exofit/mannequin/makehuman_assets.h"

namespace exofit::test {

// ../shared/data/makehuman-hm08 and ../shared/data/makehuman-hm08-posed-samples.
std::filesystem::path makeHumanAssetDir();
std::filesystem::path makeHumanSampleDir();

// The asset folder, loaded on first use; nullptr when the shared data is absent.
const mannequin::MakeHumanAssets* sharedMakeHumanAssets();

// Skips the calling test with a message naming the missing folder.
#define EXOFIT_REQUIRE_MAKEHUMAN(assetsVar)                                               \
  const mannequin::MakeHumanAssets* assetsVar = ::exofit::test::sharedMakeHumanAssets();  \
  if (assetsVar == nullptr)                                                               \
  GTEST_SKIP() << "MakeHuman assets not found at " << ::exofit::test::makeHumanAssetDir() \
               << " (shared data absent; see docs/makehuman.md)"

// A mesh as stored in a PLY file: the file's numbers (the samples: metres, floor at y = 0) and
// its polygons as written.
struct SamplePly {
  Vertices verticesM;
  std::vector<std::vector<int>> faces;
};
// Reads a binary little-endian PLY (any scalar types; x, y, z by name; list faces), keeping the
// vertex order; nullopt with a gtest failure on anything else.
std::optional<SamplePly> readSamplePly(const std::filesystem::path& path);

// The sample's JSON document.
nlohmann::json readSampleJson(const std::filesystem::path& path);

// Names of the posed samples (every NAME.json in the sample folder), sorted.
std::vector<std::string> posedSampleNames();

}  // namespace exofit::test
