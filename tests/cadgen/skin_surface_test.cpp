// SPDX-License-Identifier: GPL-3.0-or-later
// How a scan is closed into a skin: a filled scan keeps the scan's own surface, FillFirst
// repairs crossings locally, and the wrap is given the filled scan, never the open one.
#include "exofit/cadgen/skin_surface.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "test_meshes.h"

namespace exofit::cadgen {
namespace {

constexpr double kRadius = 30.0;

// A sphere scan with its top cap missing (a crop edge): faces with a vertex above z = 24 go.
Mesh openSphere() {
  const Mesh sphere = test::uvSphere(kRadius, 36, 72);
  Mesh open = sphere;
  Eigen::Index kept = 0;
  for (Eigen::Index f = 0; f < sphere.faceCount(); ++f) {
    bool high = false;
    for (int k = 0; k < 3; ++k) high |= sphere.vertices(sphere.faces(f, k), 2) > 24.0;
    if (!high) open.faces.row(kept++) = sphere.faces.row(f);
  }
  open.faces.conservativeResize(kept, 3);
  return removeUnreferencedVertices(open);
}

// The same open scan with a fold: one vertex near the equator pulled sideways over two of its
// neighbours, so its fan crosses the faces beside it, as overlapping views of a scanner do.
Mesh foldedOpenSphere() {
  Mesh m = openSphere();
  Eigen::Index best = 0;
  for (Eigen::Index v = 0; v < m.vertexCount(); ++v)
    if (std::abs(m.vertices(v, 2)) < std::abs(m.vertices(best, 2)) && m.vertices(v, 0) > 0)
      best = v;
  const Eigen::Vector3d p = m.vertices.row(best);
  const Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ().cross(p).normalized();
  m.vertices.row(best) = (p + 2.5 * (2 * std::numbers::pi * kRadius / 72) * tangent).transpose();
  return m;
}

double volumeOf(const SkinSurface& skin) { return signedVolume(skin.mesh()); }
const double kSphereVolume = 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);

TEST(SkinSurface, AFilledScanIsTheScanItself) {
  const Mesh scan = openSphere();
  const Result<SkinSurface> skin = buildSkinSurface(scan);
  ASSERT_TRUE(skin) << skin.error().message;
  EXPECT_EQ(skin->report().method, "holes filled");
  EXPECT_EQ(skin->report().holesFilled, 1);
  EXPECT_EQ(skin->report().deviationMaxMm, 0.0) << "every scan vertex is on the skin";
  // The fill closes the cap: the volume is the sphere's less a little of the cap's bulge.
  EXPECT_GT(volumeOf(*skin), 0.97 * kSphereVolume);
  EXPECT_LT(volumeOf(*skin), 1.0 * kSphereVolume);
}

TEST(SkinSurface, FillFirstRepairsCrossingFacesLocallyInsteadOfWrappingTheScan) {
  const Mesh scan = foldedOpenSphere();
  SkinSurfaceOptions fillFirst;
  fillFirst.closure = SkinClosure::FillFirst;
  const Result<SkinSurface> skin = buildSkinSurface(scan, fillFirst);
  ASSERT_TRUE(skin) << skin.error().message;
  EXPECT_GT(skin->report().crossingsRepaired, 0);
  EXPECT_TRUE(skin->report().method.starts_with("holes filled, ")) << skin->report().method;
  EXPECT_NE(skin->report().method.find("crossing face pair"), std::string::npos);
  // Away from the fold the skin is still the scan: 95 % of the scan's vertices lie on it.
  EXPECT_LT(skin->report().deviationP95Mm, 1e-9);
  EXPECT_NEAR(volumeOf(*skin), volumeOf(*buildSkinSurface(openSphere())), 0.01 * kSphereVolume);

  // --skin fill repairs the same way.
  SkinSurfaceOptions fillOnly;
  fillOnly.closure = SkinClosure::FillHoles;
  const Result<SkinSurface> filled = buildSkinSurface(scan, fillOnly);
  ASSERT_TRUE(filled) << filled.error().message;
  EXPECT_EQ(filled->report().crossingsRepaired, skin->report().crossingsRepaired);

  // Auto does not repair: the same scan goes to the wrap.
  const Result<SkinSurface> wrapped = buildSkinSurface(scan);
  ASSERT_TRUE(wrapped) << wrapped.error().message;
  EXPECT_TRUE(wrapped->report().method.starts_with("alpha wrap")) << wrapped->report().method;
  EXPECT_EQ(wrapped->report().crossingsRepaired, 0);
}

TEST(SkinSurface, TheWrapOfAnOpenScanIsASolidNotASheet) {
  // Wrapping the open scan itself let the ball through the hole, and the skin was a thin
  // sheet round both sides of the scan (volume near zero, every part then failed).
  SkinSurfaceOptions wrap;
  wrap.closure = SkinClosure::AlphaWrap;
  wrap.alphaRadiusMm = 4.0;  // the wrap is slow; a coarser ball shows the same
  const Result<SkinSurface> skin = buildSkinSurface(openSphere(), wrap);
  ASSERT_TRUE(skin) << skin.error().message;
  EXPECT_TRUE(skin->report().method.starts_with("alpha wrap"));
  EXPECT_EQ(skin->report().holesFilled, 1);
  EXPECT_GT(volumeOf(*skin), 0.97 * kSphereVolume);
  EXPECT_LT(volumeOf(*skin), 1.03 * kSphereVolume);
  EXPECT_LT(skin->signedDistanceMm(Eigen::Vector3d::Zero()), -25.0) << "the centre is inside";
}

TEST(SkinNodeStore, KeepsOneValuePerNodeOfEachSpacingAndSnapshotsInOrder) {
  SkinNodeStore store;
  EXPECT_FALSE(store.find(1.0, 0, 0, 0));
  store.store(1.0, -1, -9, 17, 2.5f);   // negative indices: the lattice is the scan frame's
  store.store(2.0, -1, -9, 17, -4.0f);  // the same indices on another lattice
  store.store(1.0, 7, 7, 7, 0.25f);
  store.store(1.0, 8, 7, 7, std::numeric_limits<float>::quiet_NaN());  // never stored
  EXPECT_EQ(store.find(1.0, -1, -9, 17), 2.5f);
  EXPECT_EQ(store.find(2.0, -1, -9, 17), -4.0f);
  EXPECT_EQ(store.find(1.0, 7, 7, 7), 0.25f);
  EXPECT_FALSE(store.find(1.0, 8, 7, 7));
  EXPECT_FALSE(store.find(1.0, -1, -9, 16));
  EXPECT_FALSE(store.find(1.25, -1, -9, 17));
  const long long far = 8LL * std::numeric_limits<std::int32_t>::max() + 5;  // past int32 blocks
  store.store(1.0, far, 0, 0, 1.0f);
  EXPECT_FALSE(store.find(1.0, far, 0, 0));
  EXPECT_FALSE(store.find(1.0, 5, 0, 0)) << "no block aliases the far node";
  EXPECT_EQ(store.nodeCount(), 3);
  std::vector<SkinNodeStore::Block> blocks;
  store.forEachBlock([&](const SkinNodeStore::Block& b) { blocks.push_back(b); });
  ASSERT_EQ(blocks.size(), 3u);  // (-1,-9,17) and (7,7,7) lie in different blocks
  EXPECT_EQ(blocks[0].spacingMm, 1.0);
  EXPECT_EQ(blocks[0].index, (std::array<std::int32_t, 3>{-1, -2, 2}));
  EXPECT_EQ(blocks[1].index, (std::array<std::int32_t, 3>{0, 0, 0}));
  EXPECT_EQ(blocks[2].spacingMm, 2.0);

  SkinNodeStore other;
  EXPECT_EQ(other.restore(SkinNodeStore::Block{.spacingMm = 1.0}), 0)
      << "an empty block adds nothing";
  other.store(1.0, 7, 7, 7, 9.0f);  // a value already held is kept
  long long added = 0;
  for (const SkinNodeStore::Block& b : blocks) added += other.restore(b);
  EXPECT_EQ(added, 2);
  EXPECT_EQ(other.find(1.0, 7, 7, 7), 9.0f);
  EXPECT_EQ(other.find(1.0, -1, -9, 17), 2.5f);
  EXPECT_EQ(other.find(2.0, -1, -9, 17), -4.0f);
  EXPECT_EQ(other.nodeCount(), 3);

  // A store read on another thread joins a skin's by swap: values and the count of stored ones
  // change sides.
  SkinNodeStore read;
  EXPECT_EQ(read.restore(blocks[0]), 1);
  EXPECT_EQ(read.storedSince(), 0) << "restored values are not new";
  read.swap(other);
  EXPECT_EQ(read.nodeCount(), 3);
  EXPECT_EQ(read.find(1.0, 7, 7, 7), 9.0f);
  EXPECT_EQ(read.storedSince(), 1);
  EXPECT_EQ(other.nodeCount(), 1);
  EXPECT_EQ(other.find(1.0, -1, -9, 17), 2.5f);
  EXPECT_FALSE(other.find(1.0, 7, 7, 7));
  EXPECT_EQ(other.storedSince(), 0);
}

// A store read from packed bytes answers from them in place; values added after it are packed
// with them into the bytes a store holding all of them from the start gives; bytes that are
// not exactly the blocks they claim, or carry a NaN value, are refused whole.
TEST(SkinNodeStore, TakesPackedBlocksAsTheyAreAndPacksThemBackWithNewValues) {
  SkinNodeStore all;
  all.store(1.0, -1, -9, 17, 2.5f);
  all.store(1.0, 7, 7, 7, 0.25f);
  all.store(2.0, 3, 4, 5, -4.0f);
  SkinNodeStore first;  // the first two values only, as an earlier run kept them
  first.store(1.0, -1, -9, 17, 2.5f);
  first.store(1.0, 7, 7, 7, 0.25f);
  const auto [bytes, blocks] = first.pack();
  EXPECT_EQ(blocks, 2);

  SkinNodeStore read;
  const std::string prefix = "header\n";
  EXPECT_EQ(read.adoptPacked(prefix + bytes, prefix.size(), blocks), 2);
  EXPECT_EQ(read.find(1.0, -1, -9, 17), 2.5f);
  EXPECT_EQ(read.find(1.0, 7, 7, 7), 0.25f);
  EXPECT_FALSE(read.find(1.0, 7, 7, 6)) << "an empty slot of a packed block";
  EXPECT_EQ(read.nodeCount(), 2);
  read.store(1.0, 7, 7, 7, 9.0f);  // a value read back is kept
  EXPECT_EQ(read.find(1.0, 7, 7, 7), 0.25f);
  read.store(1.0, 7, 7, 6, 1.5f);   // a new value in a packed block
  read.store(2.0, 3, 4, 5, -4.0f);  // and in a new block
  EXPECT_EQ(read.find(1.0, 7, 7, 6), 1.5f);
  EXPECT_EQ(read.nodeCount(), 4);
  EXPECT_EQ(read.storedSince(), 2);
  all.store(1.0, 7, 7, 6, 1.5f);
  EXPECT_EQ(read.pack(), all.pack()) << "equal stores give equal bytes";
  std::vector<SkinNodeStore::Block> visited;
  read.forEachBlock([&](const SkinNodeStore::Block& b) { visited.push_back(b); });
  ASSERT_EQ(visited.size(), 3u);
  EXPECT_EQ(visited[1].values[7 * 64 + 7 * 8 + 6], 1.5f);
  EXPECT_EQ(visited[1].values[7 * 64 + 7 * 8 + 7], 0.25f);

  // Into a store that already holds values: block by block, a value held kept.
  SkinNodeStore held;
  held.store(1.0, 7, 7, 7, 9.0f);
  EXPECT_EQ(held.adoptPacked(bytes, 0, blocks), 1);
  EXPECT_EQ(held.find(1.0, 7, 7, 7), 9.0f);
  EXPECT_EQ(held.find(1.0, -1, -9, 17), 2.5f);

  SkinNodeStore refused;
  EXPECT_FALSE(refused.adoptPacked(bytes, 0, blocks + 1)) << "fewer blocks than claimed";
  EXPECT_FALSE(refused.adoptPacked(bytes, 0, blocks - 1)) << "bytes left over";
  EXPECT_FALSE(refused.adoptPacked(bytes.substr(0, bytes.size() - 2), 0, blocks)) << "cut";
  EXPECT_FALSE(refused.adoptPacked(bytes, bytes.size() + 1, 0)) << "offset past the end";
  std::string nan = bytes;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + nan.size() - sizeof(float), &q, sizeof(float));
  EXPECT_FALSE(refused.adoptPacked(nan, 0, blocks)) << "a NaN value";
  EXPECT_EQ(refused.nodeCount(), 0);
  EXPECT_EQ(refused.adoptPacked(std::string(), 0, 0), 0) << "no blocks at all";
}

// Two parts' fields over overlapping boxes read the nodes they share from the skin's store: the
// second asks the skin only for nodes outside the first box, and both give the same value
// wherever their boxes overlap (to rounding: the weights are fractions of cells counted from
// each lattice's own corner).
TEST(SkinDistanceField, FieldsOfOneSkinShareTheirNodes) {
  const Result<SkinSurface> skin = buildSkinSurface(test::uvSphere(30.0, 24, 48));
  ASSERT_TRUE(skin) << skin.error().message;
  const Eigen::AlignedBox3d first(Eigen::Vector3d(-40, -40, -6), Eigen::Vector3d(40, 40, 6));
  const Eigen::AlignedBox3d second(Eigen::Vector3d(-40.3, -40.3, -6.3),
                                   Eigen::Vector3d(40.3, 40.3, 6.3));  // other box, same nodes
  const SkinDistanceField a(*skin, first, 1.0, 0.0);
  std::vector<Eigen::Vector3d> points;
  for (double x = -38.0; x <= 38.0; x += 2.3)
    for (double y = -38.0; y <= 38.0; y += 2.9) points.emplace_back(x, y, 0.7);
  std::vector<double> values;
  for (const Eigen::Vector3d& p : points) values.push_back(a.signedDistanceMm(p));
  const long long asked = a.exactQueries();
  EXPECT_GT(asked, 200);
  EXPECT_EQ(skin->nodes().nodeCount(), asked);
  const SkinDistanceField b(*skin, second, 1.0, 0.0);
  for (std::size_t k = 0; k < points.size(); ++k)
    EXPECT_NEAR(b.signedDistanceMm(points[k]), values[k], 1e-9) << points[k].transpose();
  EXPECT_EQ(b.exactQueries(), 0);
  // A point only the larger box covers needs new nodes.
  EXPECT_NEAR(b.signedDistanceMm({40.1, 0.0, 0.0}), 10.1, 0.05);
  EXPECT_GT(b.exactQueries(), 0);
}

}  // namespace
}  // namespace exofit::cadgen
