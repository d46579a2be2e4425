// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_test_data.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

namespace exofit::test {

std::filesystem::path makeHumanAssetDir() {
  return std::filesystem::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08";
}

std::filesystem::path makeHumanSampleDir() {
  return std::filesystem::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08-posed-samples";
}

const mannequin::MakeHumanAssets* sharedMakeHumanAssets() {
  static const std::optional<mannequin::MakeHumanAssets> assets =
      []() -> std::optional<mannequin::MakeHumanAssets> {
    if (!std::filesystem::is_directory(makeHumanAssetDir())) return std::nullopt;
    auto loaded = mannequin::loadMakeHumanAssets(makeHumanAssetDir());
    if (!loaded) {
      ADD_FAILURE() << "the shared MakeHuman assets do not load: " << loaded.error().message;
      return std::nullopt;
    }
    return std::move(*loaded);
  }();
  return assets ? &*assets : nullptr;
}

std::optional<SamplePly> readSamplePly(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "cannot open " << path;
    return std::nullopt;
  }
  std::string line;
  long vertices = -1, faces = -1;
  bool binaryLittle = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string a, b;
    long n = 0;
    words >> a >> b >> n;
    if (a == "format") binaryLittle = b == "binary_little_endian";
    if (a == "element" && b == "vertex") vertices = n;
    if (a == "element" && b == "face") faces = n;
  }
  if (!binaryLittle || vertices < 0 || faces < 0) {
    ADD_FAILURE() << path << ": not the expected binary little-endian PLY";
    return std::nullopt;
  }
  SamplePly ply;
  ply.verticesM.resize(vertices, 3);
  for (long i = 0; i < vertices; ++i) {
    float xyz[3];
    in.read(reinterpret_cast<char*>(xyz), sizeof xyz);
    for (int k = 0; k < 3; ++k) ply.verticesM(i, k) = xyz[k];
  }
  for (long f = 0; f < faces; ++f) {
    unsigned char count = 0;
    in.read(reinterpret_cast<char*>(&count), 1);
    std::vector<int> face(count);
    in.read(reinterpret_cast<char*>(face.data()), static_cast<std::streamsize>(count * 4));
    ply.faces.push_back(std::move(face));
  }
  if (!in) {
    ADD_FAILURE() << path << ": ends early";
    return std::nullopt;
  }
  return ply;
}

nlohmann::json readSampleJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<std::string> posedSampleNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(makeHumanSampleDir(), ec))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::ranges::sort(names);
  return names;
}

}  // namespace exofit::test
