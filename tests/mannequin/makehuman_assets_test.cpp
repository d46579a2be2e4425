// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_assets.h"

#include <gtest/gtest.h>

#include <fstream>

#include "makehuman_synthetic.h"
#include "makehuman_test_data.h"
#include "test_files.h"

namespace exofit::mannequin {
namespace {

using test::writeSyntheticAssets;

// Loads the synthetic folder with one file replaced and returns the error code.
ErrorCode loadErrorWith(const std::string& name, const std::string& file, const std::string& text) {
  const test::TempDir tmp("exofit_makehuman_" + name);
  const std::filesystem::path& dir = tmp.path();
  writeSyntheticAssets(dir, {{file, text}});
  const auto assets = loadMakeHumanAssets(dir);
  EXPECT_FALSE(assets) << "expected " << file << " to be refused";
  if (assets) return ErrorCode::ProcessingFailed;
  EXPECT_NE(assets.error().message.find(file.substr(file.find('/') + 1)), std::string::npos)
      << "the message names the file: " << assets.error().message;
  return assets.error().code;
}

TEST(MakeHumanAssets, LoadsTheSyntheticFolder) {
  const test::TempDir tmp("exofit_makehuman");
  const std::filesystem::path& dir = tmp.path();
  writeSyntheticAssets(dir);
  const auto assets = loadMakeHumanAssets(dir);
  ASSERT_TRUE(assets) << assets.error().message;
  const test::SyntheticIndices ix;
  EXPECT_EQ(assets->vertexCount(), ix.total);
  EXPECT_EQ(assets->bodyVertexCount, ix.bodyCount);
  EXPECT_EQ(assets->bodyPolygonCount, 6 + 6);
  EXPECT_EQ(assets->bodyTriangles.rows(), 2 * (6 + 6));
  EXPECT_EQ(assets->groups.at("joint-ground").size(), 3u);
  EXPECT_EQ(assets->bones.size(), 1u + 2u * 7u);
  const MakeHumanBone& forearm = assets->bones[assets->boneIndex.at("lowerarm01.L")];
  EXPECT_EQ(assets->bones[forearm.parent].name, "upperarm02.L");
  // Weights are normalised per vertex (the torso's are 0.9 in the file).
  for (int v = 0; v < ix.total; ++v) {
    double sum = 0.0;
    for (int k = assets->skin.offsets[v]; k < assets->skin.offsets[v + 1]; ++k)
      sum += assets->skin.weights[k];
    EXPECT_NEAR(sum, 1.0, 1e-12) << "vertex " << v;
  }
  EXPECT_EQ(assets->mirror[ix.jointsLeft + 2], ix.jointsRight + 2);
  EXPECT_TRUE(assets->targets.contains("measure/measure-test-incr.target"));
  EXPECT_TRUE(assets->targets.contains("torso/plain-test.target"));
}

TEST(MakeHumanAssets, MissingFolderOrFileIsFileNotFound) {
  const auto none = loadMakeHumanAssets("/nonexistent/makehuman");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, ErrorCode::FileNotFound);
  EXPECT_NE(none.error().message.find("3dobjs/"), std::string::npos) << "names the layout";

  const test::TempDir tmp("exofit_makehuman");
  const std::filesystem::path& dir = tmp.path();
  writeSyntheticAssets(dir);
  std::filesystem::remove(dir / "rigs/default_weights.mhw");
  const auto noWeights = loadMakeHumanAssets(dir);
  ASSERT_FALSE(noWeights);
  EXPECT_EQ(noWeights.error().code, ErrorCode::FileNotFound);
  EXPECT_NE(noWeights.error().message.find("default_weights.mhw"), std::string::npos);

  std::filesystem::remove_all(dir / "targets");
  writeSyntheticAssets(dir);
  std::filesystem::remove_all(dir / "targets");
  const auto noTargets = loadMakeHumanAssets(dir);
  ASSERT_FALSE(noTargets);
  EXPECT_EQ(noTargets.error().code, ErrorCode::FileNotFound);
}

TEST(MakeHumanAssets, CorruptObjIsNamed) {
  EXPECT_EQ(loadErrorWith("obj_number", "3dobjs/base.obj", "v 1 2 x\n"), ErrorCode::MalformedFile);
  EXPECT_EQ(
      loadErrorWith("obj_index", "3dobjs/base.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\ng body\nf 1 2 9\n"),
      ErrorCode::IndexOutOfRange);
  EXPECT_EQ(loadErrorWith("obj_nobody", "3dobjs/base.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\ng skin\nf 1 2 3\n"),
            ErrorCode::MalformedFile);
  EXPECT_EQ(loadErrorWith("obj_nan", "3dobjs/base.obj", "v 0 nan 0\n"), ErrorCode::NonFiniteValue);
  // A body group that skips vertex 0 breaks the vertex-identity promise.
  EXPECT_EQ(loadErrorWith("obj_prefix", "3dobjs/base.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\ng body\nf 2 3 4\n"),
            ErrorCode::MalformedFile);
  EXPECT_EQ(loadErrorWith("obj_empty", "3dobjs/base.obj", ""), ErrorCode::EmptyFile);
}

TEST(MakeHumanAssets, CorruptRigIsNamed) {
  EXPECT_EQ(loadErrorWith("skel_json", "rigs/default.mhskel", "{\"bones\": {"),
            ErrorCode::MalformedFile);
  EXPECT_EQ(loadErrorWith("skel_shape", "rigs/default.mhskel", "{\"bones\": []}"),
            ErrorCode::MalformedFile);
  EXPECT_EQ(loadErrorWith("skel_index", "rigs/default.mhskel",
                          "{\"bones\": {}, \"joints\": {\"a\": [100000]}}"),
            ErrorCode::IndexOutOfRange);
  EXPECT_EQ(loadErrorWith("weights_bone", "rigs/default_weights.mhw",
                          "{\"weights\": {\"no-such-bone\": [[0, 1.0]]}}"),
            ErrorCode::MalformedFile);
  // Every vertex needs a weight: an empty table leaves them all unweighted.
  EXPECT_EQ(loadErrorWith("weights_missing", "rigs/default_weights.mhw", "{\"weights\": {}}"),
            ErrorCode::MalformedFile);
  EXPECT_EQ(loadErrorWith("mirror_short", "mesh_metadata/hm08.mirror", "0 0 m\n"),
            ErrorCode::MalformedFile);
  EXPECT_EQ(loadErrorWith("mirror_index", "mesh_metadata/hm08.mirror", "0 999 m\n"),
            ErrorCode::IndexOutOfRange);
}

TEST(MakeHumanAssets, ReadsGzipAndPlainTargets) {
  const test::TempDir tmp("exofit_makehuman");
  const std::filesystem::path& dir = tmp.path();
  writeSyntheticAssets(dir);
  const auto assets = loadMakeHumanAssets(dir);
  ASSERT_TRUE(assets) << assets.error().message;
  const auto gz = readMorphTarget(assets->targets.at("measure/measure-test-incr.target"),
                                  assets->vertexCount());
  ASSERT_TRUE(gz) << gz.error().message;
  ASSERT_EQ(gz->indices.size(), 1u);  // comments and the 3-field line are skipped
  EXPECT_EQ(gz->indices[0], test::SyntheticIndices{}.jointsLeft + 3);
  EXPECT_DOUBLE_EQ(gz->offsetsDm(0, 1), -0.3);
  const auto plain =
      readMorphTarget(assets->targets.at("torso/plain-test.target"), assets->vertexCount());
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->indices.size(), 2u);
}

TEST(MakeHumanAssets, CorruptTargetsAreNamed) {
  const test::TempDir tmp("exofit_makehuman");
  const std::filesystem::path& dir = tmp.path();
  writeSyntheticAssets(dir);
  const auto file = dir / "t.target.gz";
  test::writeGzip(file, "5 0.1 0.2 0.3\n");
  const auto good = readMorphTarget(file, 47);
  ASSERT_TRUE(good) << good.error().message;

  test::writeGzip(file, "999 0.1 0.2 0.3\n");
  EXPECT_EQ(readMorphTarget(file, 47).error().code, ErrorCode::IndexOutOfRange);
  test::writeGzip(file, "5 0.1 zero 0.3\n");
  EXPECT_EQ(readMorphTarget(file, 47).error().code, ErrorCode::MalformedFile);
  test::writeGzip(file, "5 0.1 inf 0.3\n");
  EXPECT_EQ(readMorphTarget(file, 47).error().code, ErrorCode::NonFiniteValue);

  // Cut a valid gzip stream short.
  std::string text;
  for (int i = 0; i < 2000; ++i) text += std::to_string(i % 47) + " 0.123456 0.654321 0.5\n";
  test::writeGzip(file, text);
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  const auto cut = readMorphTarget(file, 47);
  ASSERT_FALSE(cut);
  EXPECT_EQ(cut.error().code, ErrorCode::TruncatedFile) << cut.error().message;

  // A gzip header followed by garbage.
  std::ofstream(file, std::ios::binary) << std::string("\x1f\x8b\x08\x00garbage-garbage", 19);
  const auto garbage = readMorphTarget(file, 47);
  ASSERT_FALSE(garbage);
  EXPECT_TRUE(garbage.error().code == ErrorCode::MalformedFile ||
              garbage.error().code == ErrorCode::TruncatedFile)
      << garbage.error().message;
  EXPECT_EQ(readMorphTarget(dir / "none.target.gz", 47).error().code, ErrorCode::FileNotFound);
}

TEST(MakeHumanAssets, ResolvesTargetNames) {
  const test::TempDir tmp("exofit_makehuman");
  const std::filesystem::path& dir = tmp.path();
  writeSyntheticAssets(dir);
  const auto assets = loadMakeHumanAssets(dir);
  ASSERT_TRUE(assets) << assets.error().message;
  for (const char* name :
       {"measure/measure-test-incr.target", "measure/measure-test-incr",
        "measure/measure-test-incr.target.gz", "targets/measure/measure-test-incr.target",
        "measure-test-incr", "/somewhere/assets/targets/measure/measure-test-incr.target.gz"})
    EXPECT_EQ(resolveTargetName(*assets, name).value_or("?"), "measure/measure-test-incr.target")
        << name;
  const auto unknown = resolveTargetName(*assets, "measure-nothing");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(unknown.error().message.find("--list-targets"), std::string::npos);
}

TEST(MakeHumanAssets, LoadsTheSharedAssets) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  // The counts SOURCE.md states for hm08.
  EXPECT_EQ(assets->vertexCount(), 19158);
  EXPECT_EQ(assets->bodyVertexCount, 13380);
  EXPECT_EQ(assets->bodyPolygonCount, 13378);
  EXPECT_EQ(assets->bones.size(), 163u);
  EXPECT_EQ(assets->joints.size(), 326u);
  EXPECT_EQ(assets->groups.at("joint-l-clavicle").front(), 14054);
  EXPECT_EQ(assets->groups.at("joint-ground").front(), 19150);
  EXPECT_EQ(assets->mirror[8274], 1602);  // acromion, left → right
  EXPECT_EQ(assets->targets.size(), 12u + 36u + 72u + 72u + 12u + 44u + 12u);
}

}  // namespace
}  // namespace exofit::mannequin
