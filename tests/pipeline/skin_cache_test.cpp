// SPDX-License-Identifier: GPL-3.0-or-later
#include "skin_cache.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "exofit/cadgen/part_gate.h"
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

// The node distances a run's parts needed come back bit for bit into a new skin's store, so a
// field over the same box asks the skin for none of them; a file under another key, truncated
// or changed, adds nothing.
TEST(SkinCache, NodeDistancesReadBackBitForBitAndSpareTheSkinItsQueries) {
  test::TempDir dir("exofit_skin_nodes");
  const fs::path file = dir.path() / ".cache" / "skin.nodes.bin";
  const cadgen::SkinSurface skin = sphereSkin();
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-40, -40, -8), Eigen::Vector3d(40, 40, 8));
  std::vector<double> values;
  {
    const cadgen::SkinDistanceField field(skin, box);
    for (double x = -35.0; x <= 35.0; x += 3.7)
      for (double y = -35.0; y <= 35.0; y += 4.1)
        values.push_back(field.signedDistanceMm({x, y, 1.3}));
    EXPECT_GT(field.exactQueries(), 100);
  }
  ASSERT_TRUE(writeNodeCache(file, "key-1", skin.nodes()));

  const cadgen::SkinSurface again = sphereSkin();
  EXPECT_EQ(readNodeCache(file, "key-2", again.nodes()), 0) << "another skin";
  const std::string bytes = bytesOf(file);
  writeBytes(file, bytes.substr(0, bytes.size() - 10));
  EXPECT_EQ(readNodeCache(file, "key-1", again.nodes()), 0) << "truncated";
  std::string flipped = bytes;
  flipped[flipped.size() - 7] ^= 0x01;
  writeBytes(file, flipped);
  EXPECT_EQ(readNodeCache(file, "key-1", again.nodes()), 0) << "a changed byte";
  writeBytes(file, "exofit-skin-nodes 1\n{\"key\":\"key-1\",\"blocks\":\"many\"}\n");
  EXPECT_EQ(readNodeCache(file, "key-1", again.nodes()), 0) << "a count that is not a number";
  EXPECT_EQ(again.nodes().nodeCount(), 0);

  writeBytes(file, bytes);
  EXPECT_EQ(readNodeCache(file, "key-1", again.nodes()), skin.nodes().nodeCount());
  const cadgen::SkinDistanceField field(again, box);
  std::size_t k = 0;
  for (double x = -35.0; x <= 35.0; x += 3.7)
    for (double y = -35.0; y <= 35.0; y += 4.1)
      EXPECT_EQ(field.signedDistanceMm({x, y, 1.3}), values[k++]) << x << " " << y;
  EXPECT_EQ(field.exactQueries(), 0) << "every node came from the file";

  // Nodes a later run adds are kept with those read back: the file written then is the one a
  // store that computed them all gives.
  const Eigen::AlignedBox3d wider(Eigen::Vector3d(-40, -40, -8), Eigen::Vector3d(40, 40, 16));
  const cadgen::SkinDistanceField more(again, wider);
  const cadgen::SkinDistanceField fresh(skin, wider);
  for (double x = -35.0; x <= 35.0; x += 3.7)
    for (double z = -6.0; z <= 15.0; z += 2.9) {
      EXPECT_EQ(more.signedDistanceMm({x, 2.0, z}), fresh.signedDistanceMm({x, 2.0, z}));
    }
  EXPECT_GT(more.exactQueries(), 0);
  const fs::path rewritten = dir.path() / "rewritten.bin";
  const fs::path direct = dir.path() / "direct.bin";
  ASSERT_TRUE(writeNodeCache(rewritten, "key-1", again.nodes()));
  ASSERT_TRUE(writeNodeCache(direct, "key-1", skin.nodes()));
  EXPECT_EQ(bytesOf(rewritten), bytesOf(direct));
}

// A part kept between runs reads back as it was stored: the mesh bit for bit and every figure of
// its gate report and fit statistics (doubles with 17 significant digits); under another key,
// truncated or with a flipped byte it is a miss, and so is a figure that is not finite (written
// as null), so the part is built again rather than read wrong.
TEST(SkinCache, APartReadsBackWithItsGateAndFitBitForBit) {
  test::TempDir dir("exofit_part_cache");
  const fs::path file = dir.path() / ".cache" / "parts-auto" / "ring.bin";
  cadgen::KeptPart part;
  part.mesh = test::uvSphere(20.0, 16, 32);
  part.mesh.vertices.col(0) *= 1.0 / 3.0;  // digits that do not end early
  part.gate = cadgen::gatePart(part.mesh, {.minWallMm = 3.0, .printerResolutionMm = 0.4});
  ASSERT_FALSE(part.gate.checks.empty());
  ASSERT_TRUE(part.gate.volumeMm3);
  part.fit = FitStatistics{.targetGapMm = 2.0,
                           .innerAreaMm2 = 1234.5678901234567,
                           .meanMm = 2.0 / 3.0,
                           .p5Mm = 1.7,
                           .p95Mm = 2.2,
                           .minMm = -0.1,
                           .maxMm = 4.0,
                           .fractionWithinTolerance = 0.9512345,
                           .passed = true};
  ASSERT_TRUE(writePartCache(file, "key-1", part));
  const std::optional<cadgen::KeptPart> back = readPartCache(file, "key-1");
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->mesh.vertices == part.mesh.vertices);
  EXPECT_TRUE(back->mesh.faces == part.mesh.faces);
  const GateReport &g = back->gate, &h = part.gate;
  ASSERT_EQ(g.checks.size(), h.checks.size());
  for (std::size_t k = 0; k < g.checks.size(); ++k) {
    EXPECT_EQ(g.checks[k].criterion, h.checks[k].criterion);
    EXPECT_EQ(g.checks[k].outcome, h.checks[k].outcome);
    EXPECT_EQ(g.checks[k].detail, h.checks[k].detail);
    EXPECT_EQ(g.checks[k].measured, h.checks[k].measured);
    EXPECT_EQ(g.checks[k].required, h.checks[k].required);
  }
  EXPECT_EQ(g.vertexCount, h.vertexCount);
  EXPECT_EQ(g.faceCount, h.faceCount);
  EXPECT_EQ(g.components, h.components);
  EXPECT_EQ(g.thinFaces, h.thinFaces);
  EXPECT_EQ(g.areaMm2, h.areaMm2);
  EXPECT_EQ(g.volumeMm3, h.volumeMm3);
  EXPECT_EQ(g.minWallMm, h.minWallMm);
  EXPECT_EQ(g.thinnestMm, h.thinnestMm);
  EXPECT_TRUE(g.boundsMm.min() == h.boundsMm.min() && g.boundsMm.max() == h.boundsMm.max());
  ASSERT_TRUE(back->fit);
  EXPECT_EQ(back->fit->innerAreaMm2, part.fit->innerAreaMm2);
  EXPECT_EQ(back->fit->meanMm, part.fit->meanMm);
  EXPECT_EQ(back->fit->fractionWithinTolerance, part.fit->fractionWithinTolerance);
  EXPECT_EQ(back->fit->passed, part.fit->passed);

  EXPECT_FALSE(readPartCache(file, "key-2")) << "another key";
  const std::string bytes = bytesOf(file);
  writeBytes(file, bytes.substr(0, bytes.size() - 100));
  EXPECT_FALSE(readPartCache(file, "key-1")) << "truncated";
  std::string flipped = bytes;
  flipped[flipped.size() - 11] ^= 0x04;
  writeBytes(file, flipped);
  EXPECT_FALSE(readPartCache(file, "key-1")) << "flipped byte";

  cadgen::KeptPart odd = part;
  odd.gate.areaMm2 = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(writePartCache(file, "key-1", odd));
  EXPECT_FALSE(readPartCache(file, "key-1")) << "a figure that is not finite";
}

// The part folder keeps the last four versions of each part used, so a re-run that goes back to
// an earlier correction finds the parts built for it; a version found again counts as used, and
// one part's versions do not count against another's (inner_ring against inner_ring_clamp).
TEST(SkinCache, ThePartFolderKeepsTheLastFourVersionsOfEachPartUsed) {
  test::TempDir dir("exofit_part_versions");
  const fs::path folder = dir.path() / ".cache" / "parts-auto";
  PartCacheFolder memo(folder, "skin-key");
  auto partOf = [](double size) {
    cadgen::KeptPart p;
    p.mesh = test::box(size, 10, 8);
    p.gate = cadgen::gatePart(p.mesh, {.minWallMm = 2.0});
    return p;
  };
  for (int v = 1; v <= 5; ++v)
    ASSERT_TRUE(memo.keep("inner_ring", fmt::format("recipe {}", v), partOf(10.0 + v)));
  ASSERT_TRUE(memo.keep("inner_ring_clamp", "recipe 1", partOf(30.0)));
  EXPECT_FALSE(memo.find("inner_ring", "recipe 1")) << "the oldest of five goes";
  for (int v = 2; v <= 5; ++v) {
    const std::optional<cadgen::KeptPart> back =
        memo.find("inner_ring", fmt::format("recipe {}", v));
    ASSERT_TRUE(back) << v;
    EXPECT_TRUE(back->mesh.vertices == partOf(10.0 + v).mesh.vertices) << v;
  }
  EXPECT_TRUE(memo.find("inner_ring_clamp", "recipe 1"));
  // Found again, version 2 is now the most recently used: a sixth version pushes out version 3.
  ASSERT_TRUE(memo.find("inner_ring", "recipe 2"));
  ASSERT_TRUE(memo.keep("inner_ring", "recipe 6", partOf(16.0)));
  EXPECT_TRUE(memo.find("inner_ring", "recipe 2"));
  EXPECT_FALSE(memo.find("inner_ring", "recipe 3"));
  EXPECT_TRUE(memo.find("inner_ring", "recipe 6"));
  EXPECT_TRUE(memo.find("inner_ring_clamp", "recipe 1"));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) files += entry.is_regular_file();
  EXPECT_EQ(files, 5) << "four inner rings and one clamp";
  EXPECT_EQ(memo.file("inner_ring", "recipe 2").filename().string().size(),
            std::string("inner_ring-0123456789abcdef.bin").size());
  // A part file of the builds before versions (NAME.bin) is removed when its part is kept.
  writeBytes(folder / "inner_ring_clamp.bin", "old");
  ASSERT_TRUE(memo.keep("inner_ring_clamp", "recipe 2", partOf(31.0)));
  EXPECT_FALSE(fs::exists(folder / "inner_ring_clamp.bin"));
}

}  // namespace
}  // namespace exofit::pipeline::detail
