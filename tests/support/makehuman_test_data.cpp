// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_test_data.h"

#include <algorithm>
#include <cstdint>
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

namespace {

// Size in bytes of a PLY scalar type; 0 when unknown.
int plyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Reads one little-endian scalar of `type` as a double.
double readPlyScalar(std::istream& in, const std::string& type) {
  unsigned char b[8] = {};
  in.read(reinterpret_cast<char*>(b), plyTypeSize(type));
  auto as = [&b]<class T>(T) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  if (type == "char" || type == "int8") return as(std::int8_t{});
  if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
  if (type == "short" || type == "int16") return as(std::int16_t{});
  if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
  if (type == "int" || type == "int32") return as(std::int32_t{});
  if (type == "uint" || type == "uint32") return as(std::uint32_t{});
  if (type == "float" || type == "float32") return as(float{});
  return as(double{});
}

}  // namespace

std::optional<SamplePly> readSamplePly(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "cannot open " << path;
    return std::nullopt;
  }
  struct Property {
    std::string name, type, countType;  // countType set for list properties
  };
  struct Element {
    std::string name;
    long count = 0;
    std::vector<Property> properties;
  };
  std::vector<Element> elements;
  std::string line;
  bool binaryLittle = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> word;
      binaryLittle = word == "binary_little_endian";
    } else if (word == "element") {
      Element e;
      words >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      Property p;
      words >> p.type;
      if (p.type == "list") words >> p.countType >> p.type;
      words >> p.name;
      elements.back().properties.push_back(p);
    }
  }
  if (!binaryLittle) {
    ADD_FAILURE() << path << ": not a binary little-endian PLY";
    return std::nullopt;
  }
  SamplePly ply;
  for (const Element& e : elements) {
    if (e.name == "vertex") ply.verticesM.resize(e.count, 3);
    for (long i = 0; i < e.count; ++i) {
      std::vector<int> face;
      for (const Property& p : e.properties) {
        if (!p.countType.empty()) {
          const int n = static_cast<int>(readPlyScalar(in, p.countType));
          for (int k = 0; k < n; ++k) face.push_back(static_cast<int>(readPlyScalar(in, p.type)));
          continue;
        }
        const double value = readPlyScalar(in, p.type);
        if (e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z"))
          ply.verticesM(i, p.name[0] - 'x') = value;
      }
      if (e.name == "face") ply.faces.push_back(std::move(face));
    }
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
