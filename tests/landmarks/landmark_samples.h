// SPDX-License-Identifier: GPL-3.0-or-later
// Test bodies for the landmark tests: the MakeHuman posed samples in shared/data (skipped when
// absent) with their truth joint centres, in mm.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "exofit/io/mesh_io.h"

namespace exofit::test {

inline std::filesystem::path posedSampleDir() {
  return std::filesystem::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08-posed-samples";
}

struct PosedSample {
  Mesh mesh;                                 // mm, the file's frame
  Eigen::Vector3d gh, elbow, wrist, scSkin;  // left arm truth, mm
  Eigen::Vector3d humerusAxis;               // unit
};

inline Eigen::Vector3d mm(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()) * 1000.0;
}

// Loads NAME.ply and NAME.json, or nullopt when the shared data is absent.
inline std::optional<PosedSample> loadPosedSample(const std::string& name) {
  const auto dir = posedSampleDir();
  if (!std::filesystem::exists(dir / (name + ".ply"))) return std::nullopt;
  io::MeshReadOptions read;
  read.units = LengthUnit::Metre;
  auto loaded = io::readMesh(dir / (name + ".ply"), read);
  if (!loaded) return std::nullopt;
  std::ifstream in(dir / (name + ".json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& l = j["ground_truth_posed"]["L"];
  PosedSample s;
  s.mesh = loaded->mesh;
  s.gh = mm(l["GH"]);
  s.elbow = mm(l["elbow"]);
  s.wrist = mm(l["wrist"]);
  s.scSkin = mm(l["SC_skin_anterior"]["xyz"]);
  s.humerusAxis = (s.elbow - s.gh).normalized();
  return s;
}

#define EXOFIT_REQUIRE_SAMPLE(var, name)                                     \
  auto var = ::exofit::test::loadPosedSample(name);                          \
  if (!var)                                                                  \
  GTEST_SKIP() << "shared data absent: " << ::exofit::test::posedSampleDir() \
               << " (MakeHuman posed samples)"

}  // namespace exofit::test
