// SPDX-License-Identifier: GPL-3.0-or-later
// scripts/make-samples.sh with the built exofit remakes samples/ exactly: the same PLY bytes (or,
// should another machine's floating point differ, the same faces and vertices within 1e-6 mm)
// and the same truth (numbers within 1e-9; the version stamps are not compared, so a version
// bump alone does not call for new samples). Minutes of work: label slow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "exofit/io/mesh_io.h"
#include "test_files.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;

// Appends to `diffs` every place where two JSON documents differ (numbers within `tol`).
void compareJson(const nlohmann::json& a, const nlohmann::json& b, const std::string& where,
                 double tol, std::vector<std::string>& diffs) {
  if (a.is_number() && b.is_number()) {
    if (!(std::abs(a.get<double>() - b.get<double>()) <= tol))
      diffs.push_back(where + ": " + a.dump() + " vs " + b.dump());
    return;
  }
  if (a.type() != b.type()) {
    diffs.push_back(where + ": " + a.dump() + " vs " + b.dump());
    return;
  }
  if (a.is_object()) {
    for (const auto& [k, v] : a.items())
      if (!b.contains(k))
        diffs.push_back(where + "/" + k + ": missing in the regenerated file");
      else
        compareJson(v, b.at(k), where + "/" + k, tol, diffs);
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) diffs.push_back(where + "/" + k + ": not in the committed file");
    return;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) {
      diffs.push_back(where + ": arrays of " + std::to_string(a.size()) + " and " +
                      std::to_string(b.size()));
      return;
    }
    for (size_t i = 0; i < a.size(); ++i)
      compareJson(a[i], b[i], where + "/" + std::to_string(i), tol, diffs);
    return;
  }
  if (a != b) diffs.push_back(where + ": " + a.dump() + " vs " + b.dump());
}

// The truth without the fields that carry the exofit version.
nlohmann::json truthWithoutVersion(const fs::path& path) {
  nlohmann::json doc = nlohmann::json::parse(test::readBytes(path));
  doc.erase("generator");
  doc["provenance"].erase("exofit_version");
  doc["provenance"].erase("body_generator");
  return doc;
}

TEST(SamplesRegeneration, MakeSamplesScriptRemakesTheCommittedSamples) {
  const fs::path source(EXOFIT_SOURCE_DIR);
  const test::TempDir dir("exofit_samples");
  const fs::path log = dir / "make-samples.log";
  const std::string command = "bash '" + (source / "scripts/make-samples.sh").string() +
                              "' --exofit '" + EXOFIT_CLI_PATH + "' --out '" +
                              (dir / "out").string() + "' > '" + log.string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << test::readBytes(log);
  for (const char* name : {"subject_a", "subject_b", "subject_c"}) {
    SCOPED_TRACE(name);
    const fs::path committed = source / "samples" / (std::string(name) + ".ply");
    const fs::path remade = dir / "out" / (std::string(name) + ".ply");
    if (test::readBytes(committed) != test::readBytes(remade)) {
      const auto a = io::readMesh(committed);
      const auto b = io::readMesh(remade);
      ASSERT_TRUE(a) << a.error().message;
      ASSERT_TRUE(b) << b.error().message;
      ASSERT_EQ(a->mesh.vertexCount(), b->mesh.vertexCount());
      ASSERT_TRUE(a->mesh.faces == b->mesh.faces) << "same vertex count, other faces";
      const double maxDiff = (a->mesh.vertices - b->mesh.vertices).cwiseAbs().maxCoeff();
      EXPECT_LE(maxDiff, 1e-6) << "vertices differ by up to " << maxDiff << " mm";
    }
    std::vector<std::string> diffs;
    compareJson(truthWithoutVersion(source / "samples" / (std::string(name) + ".truth.json")),
                truthWithoutVersion(dir / "out" / (std::string(name) + ".truth.json")), "", 1e-9,
                diffs);
    EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences, first: " << diffs.front()
                               << "\n(after a deliberate change, run scripts/make-samples.sh)";
  }
}

}  // namespace
}  // namespace exofit
