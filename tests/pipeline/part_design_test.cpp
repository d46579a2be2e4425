// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/part_design.h"

#include <gtest/gtest.h>

#include "exofit/cadgen/part_gate.h"
#include "exofit/io/mesh_io.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit::pipeline {
namespace {

cadgen::GeneratedPart part(const std::string& name, Mesh mesh) {
  cadgen::GeneratedPart p;
  p.mesh = std::move(mesh);
  p.record.name = name;
  p.record.role = "test";
  p.record.gate = cadgen::gatePart(p.mesh, {.minWallMm = 2.0});
  return p;
}

TEST(PartDesign, WritesPassingPartsAndKeepsFailedOnesOutOfTheFinalFiles) {
  cadgen::PartSet set;
  set.parts.push_back(part("block", test::box(20, 10, 8)));
  Mesh open = test::box(20, 10, 8);
  open.faces.conservativeResize(open.faces.rows() - 1, 3);  // a hole: fails "closed"
  set.parts.push_back(part("open_block", open));
  for (const cadgen::GeneratedPart& p : set.parts) set.manifest.parts.push_back(p.record);
  ASSERT_TRUE(set.parts[0].record.gate.passed());
  ASSERT_FALSE(set.parts[1].record.gate.passed());

  const test::TempDir dir;
  ASSERT_TRUE(writePartSet(dir.path(), set));
  EXPECT_EQ(set.manifest.parts[0].file, "parts/block.stl");
  EXPECT_TRUE(set.manifest.parts[1].file.empty());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "parts" / "open_block.stl"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "assembly.3mf"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "parts.json"));
  // The STL holds the part in mm, as the gate saw it.
  const Result<io::LoadedMesh> back =
      io::readMesh(dir.path() / "parts" / "block.stl",
                   {.units = LengthUnit::Millimetre, .requireBodySize = false});
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->mesh.faces.rows(), set.parts[0].mesh.faces.rows());
  EXPECT_TRUE(cadgen::gatePart(back->mesh, {.minWallMm = 2.0}).passed());
  EXPECT_FALSE(allPartsPassed(set.manifest));
}

TEST(PartDesign, RefusesParametersWithoutAnUpperArmThickness) {
  SubjectParameters p;  // t = 0
  const Result<cadgen::PartSet> set = designParts(test::box(100, 100, 100), p);
  ASSERT_FALSE(set);
  EXPECT_EQ(set.error().code, ErrorCode::InvalidParameters);
}

}  // namespace
}  // namespace exofit::pipeline
