// SPDX-License-Identifier: GPL-3.0-or-later
#include "skin_cache.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_files.h"
#include "test_meshes.h"

namespace exofit::pipeline::detail {
namespace {

namespace fs = std::filesystem;

cadgen::SkinSurface sphereSkin() {
  auto skin = cadgen::buildSkinSurface(test::uvSphere(30.0, 24, 48));
  EXPECT_TRUE(skin) << (skin ? "" : skin.error().message);
  return std::move(*skin);
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(SkinCache, ReadsBackTheSameSkinBitForBit) {
  test::TempDir dir("exofit_skin_cache");
  const fs::path file = dir.path() / ".cache" / "skin.bin";
  const cadgen::SkinSurface skin = sphereSkin();
  ASSERT_TRUE(writeSkinCache(file, "key-1", skin));
  const std::optional<cadgen::SkinSurface> back = readSkinCache(file, "key-1");
  ASSERT_TRUE(back);
  ASSERT_EQ(back->mesh().vertexCount(), skin.mesh().vertexCount());
  ASSERT_EQ(back->mesh().faceCount(), skin.mesh().faceCount());
  EXPECT_TRUE(back->mesh().vertices == skin.mesh().vertices);
  EXPECT_TRUE(back->mesh().faces == skin.mesh().faces);
  EXPECT_EQ(back->report().method, skin.report().method);
  EXPECT_EQ(back->report().faces, skin.report().faces);
  EXPECT_EQ(back->report().deviationP95Mm, skin.report().deviationP95Mm);
  // The same distances, not merely close ones: the parts built on it are the same files.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(31.3, 2.0, -4.0),
                                   Eigen::Vector3d(-10, 25, 12), Eigen::Vector3d(70, 70, 70)})
    EXPECT_EQ(back->signedDistanceMm(p), skin.signedDistanceMm(p)) << p.transpose();
  EXPECT_LT(back->signedDistanceMm(Eigen::Vector3d::Zero()), -29.0);
}

TEST(SkinCache, AnotherKeyOrADamagedFileIsAMiss) {
  test::TempDir dir("exofit_skin_cache_miss");
  const fs::path file = dir.path() / "skin.bin";
  EXPECT_FALSE(readSkinCache(file, "key-1")) << "no file";
  ASSERT_TRUE(writeSkinCache(file, "key-1", sphereSkin()));
  EXPECT_FALSE(readSkinCache(file, "key-2")) << "another scan or other closure options";
  const std::string bytes = bytesOf(file);

  writeBytes(file, bytes.substr(0, bytes.size() - 100));
  EXPECT_FALSE(readSkinCache(file, "key-1")) << "truncated";

  std::string flipped = bytes;
  flipped[flipped.size() - 5000] ^= 0x10;
  writeBytes(file, flipped);
  EXPECT_FALSE(readSkinCache(file, "key-1")) << "a changed byte in the payload";

  writeBytes(file, "exofit-skin-cache 1\n{\"key\":\"key-1\"}\n");
  EXPECT_FALSE(readSkinCache(file, "key-1")) << "a header without counts";

  writeBytes(file, "exofit-skin-cache 1\n{\"key\":17}\n");
  EXPECT_FALSE(readSkinCache(file, "key-1")) << "a key that is not a string";

  writeBytes(file, "not a cache at all");
  EXPECT_FALSE(readSkinCache(file, "key-1"));

  writeBytes(file, bytes);
  EXPECT_TRUE(readSkinCache(file, "key-1")) << "the intact file still reads";
}

TEST(SkinCache, WritingIntoAFileWhereAFolderMustBeFailsWithTheCause) {
  test::TempDir dir("exofit_skin_cache_unwritable");
  writeBytes(dir.path() / "blocker", "x");
  const Status s = writeSkinCache(dir.path() / "blocker" / "skin.bin", "k", sphereSkin());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::OutputWriteFailed);
}

}  // namespace
}  // namespace exofit::pipeline::detail
