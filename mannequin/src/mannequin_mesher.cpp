// SPDX-License-Identifier: GPL-3.0-or-later
// Meshing the mannequin's implicit surface with OpenVDB: the field is sampled into a narrow-band
// level set leaf by leaf (skipping leaves the surface cannot reach and nodes that cannot change
// a value there), sign-flood-filled, and turned into quads by tools::volumeToMesh.
#include <fmt/format.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>

#include "exofit/core/mesh_validation.h"
#include "exofit/mannequin/mannequin.h"
#include "mannequin_model_impl.h"

namespace exofit::mannequin {

namespace {

using detail::Vec3;
using LeafT = openvdb::FloatTree::LeafNodeType;
constexpr int kLeaf = static_cast<int>(LeafT::DIM);  // 8 voxels
constexpr int kTileLeaves = 4;                       // tiles of 4×4×4 leaves
constexpr int kSub = 4;                              // sub-blocks of 4³ voxels per leaf
constexpr double kBandVoxels = 3.0;                  // narrow band half-width

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

struct TileResult {
  std::vector<std::unique_ptr<LeafT>> leaves;
  long long evaluations = 0;
  long long active = 0;
};

// Samples one tile: culls nodes for the tile, then per leaf, then evaluates the leaf's voxels.
TileResult fillTile(const MannequinModel::Impl& impl, const openvdb::Coord& tileOrigin, double h,
                    const std::vector<int>& allNodes) {
  const detail::ImplicitBody& body = impl.anatomy.body;
  const double band = kBandVoxels * h;
  const float background = static_cast<float>(band);
  TileResult out;
  const auto centreOf = [&](const openvdb::Coord& origin, int voxels) {
    const double c = 0.5 * (voxels - 1);
    return impl.toModel(Vec3((origin.x() + c) * h, (origin.y() + c) * h, (origin.z() + c) * h));
  };
  const int tileVoxels = kLeaf * kTileLeaves;
  const double tileRadius = 0.5 * std::sqrt(3.0) * (tileVoxels - 1) * h;
  std::vector<int> tileNodes, leafNodes, subNodes;
  const double subRadius = 0.5 * std::sqrt(3.0) * (kSub - 1) * h;
  const Vec3 tc = centreOf(tileOrigin, tileVoxels);
  body.relevantNodes(tc, tileRadius, band, allNodes, tileNodes);
  out.evaluations += static_cast<long long>(allNodes.size() + tileNodes.size());
  if (std::abs(body.evaluate(tc, tileNodes)) - detail::kLipschitzBound * tileRadius > band)
    return out;
  const double leafRadius = 0.5 * std::sqrt(3.0) * (kLeaf - 1) * h;
  for (int i = 0; i < kTileLeaves; ++i)
    for (int j = 0; j < kTileLeaves; ++j)
      for (int k = 0; k < kTileLeaves; ++k) {
        const openvdb::Coord lo = tileOrigin.offsetBy(i * kLeaf, j * kLeaf, k * kLeaf);
        const Vec3 lc = centreOf(lo, kLeaf);
        body.relevantNodes(lc, leafRadius, band, tileNodes, leafNodes);
        out.evaluations += static_cast<long long>(tileNodes.size() + leafNodes.size());
        if (std::abs(body.evaluate(lc, leafNodes)) - detail::kLipschitzBound * leafRadius > band)
          continue;
        auto leaf = std::make_unique<LeafT>(lo, background);
        long long active = 0;
        // Sub-blocks of 4³ voxels: cull again, skip those the surface cannot reach (their
        // voxels keep the sign of the block's centre).
        for (int bx = 0; bx < kLeaf; bx += kSub)
          for (int by = 0; by < kLeaf; by += kSub)
            for (int bz = 0; bz < kLeaf; bz += kSub) {
              const openvdb::Coord so = lo.offsetBy(bx, by, bz);
              const Vec3 sc = centreOf(so, kSub);
              body.relevantNodes(sc, subRadius, band, leafNodes, subNodes);
              out.evaluations += static_cast<long long>(leafNodes.size() + subNodes.size());
              const double fc = body.evaluate(sc, subNodes);
              const bool skip = std::abs(fc) - detail::kLipschitzBound * subRadius > band;
              for (int x = 0; x < kSub; ++x)
                for (int y = 0; y < kSub; ++y)
                  for (int z = 0; z < kSub; ++z) {
                    const openvdb::Coord ijk = so.offsetBy(x, y, z);
                    const openvdb::Index offset = LeafT::coordToOffset(ijk);
                    if (skip) {
                      leaf->setValueOff(offset, fc > 0 ? background : -background);
                      continue;
                    }
                    const Vec3 p = impl.toModel(Vec3(ijk.x() * h, ijk.y() * h, ijk.z() * h));
                    const double v = body.evaluate(p, subNodes);
                    if (std::abs(v) < band) {
                      leaf->setValueOn(offset, static_cast<float>(v));
                      ++active;
                    } else {
                      leaf->setValueOff(offset, v > 0 ? background : -background);
                    }
                  }
              if (!skip)
                out.evaluations += static_cast<long long>(subNodes.size()) * kSub * kSub * kSub;
            }
        if (active == 0) continue;
        out.active += active;
        out.leaves.push_back(std::move(leaf));
      }
  return out;
}

}  // namespace

Result<Mesh> meshMannequin(const MannequinModel& model, double h, const ProgressCallback& progress,
                           MeshingStats* stats) {
  if (!std::isfinite(h) || h < kMinResolutionMm || h > kMaxResolutionMm)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("--resolution {} mm: choose a voxel size in {}–{} mm", h,
                            kMinResolutionMm, kMaxResolutionMm));
  openvdb::initialize();
  const MannequinModel::Impl& impl = model.impl();
  const auto start = std::chrono::steady_clock::now();
  const double band = kBandVoxels * h;
  Eigen::AlignedBox3d box = model.boundsMm();
  box.extend(box.min() - Vec3::Constant(band + 2 * h));
  box.extend(box.max() + Vec3::Constant(band + 2 * h));
  const int tileVoxels = kLeaf * kTileLeaves;
  openvdb::Coord lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = floorDiv(static_cast<int>(std::floor(box.min()[a] / h)), tileVoxels) * tileVoxels;
    hi[a] = floorDiv(static_cast<int>(std::ceil(box.max()[a] / h)), tileVoxels) * tileVoxels;
  }
  std::vector<openvdb::Coord> tiles;
  for (int x = lo.x(); x <= hi.x(); x += tileVoxels)
    for (int y = lo.y(); y <= hi.y(); y += tileVoxels)
      for (int z = lo.z(); z <= hi.z(); z += tileVoxels) tiles.emplace_back(x, y, z);
  std::vector<int> allNodes(impl.anatomy.body.nodes().size());
  std::iota(allNodes.begin(), allNodes.end(), 0);

  std::vector<TileResult> results(tiles.size());
  std::atomic<size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) {
                        results[i] = fillTile(impl, tiles[i], h, allNodes);
                        const size_t n = ++done;
                        if (progress && n % 64 == 0)
                          progress("mannequin: level set", static_cast<double>(n) / tiles.size());
                      }
                    });
  if (progress) progress("mannequin: level set", 1.0);

  auto grid = openvdb::FloatGrid::create(static_cast<float>(band));
  grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  MeshingStats st;
  st.resolutionMm = h;
  for (TileResult& r : results) {
    st.evaluations += r.evaluations;
    st.activeVoxels += r.active;
    for (auto& leaf : r.leaves) grid->tree().addLeaf(leaf.release());
  }
  results.clear();
  openvdb::tools::signedFloodFill(grid->tree());
  st.fillSeconds = seconds(start);

  const auto meshStart = std::chrono::steady_clock::now();
  if (progress) progress("mannequin: mesh", 0.0);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, 0.0);
  grid.reset();
  Mesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    for (int a = 0; a < 3; ++a) mesh.vertices(static_cast<Eigen::Index>(i), a) = points[i][a];
  mesh.faces.resize(static_cast<Eigen::Index>(triangles.size() + 2 * quads.size()), 3);
  Eigen::Index f = 0;
  for (const auto& t : triangles) mesh.faces.row(f++) << int(t[0]), int(t[1]), int(t[2]);
  const auto sq = [&](unsigned a, unsigned b) {
    return (mesh.vertices.row(a) - mesh.vertices.row(b)).squaredNorm();
  };
  // Each quad becomes two triangles split along its shorter diagonal.
  for (const auto& q : quads) {
    if (sq(q[0], q[2]) <= sq(q[1], q[3])) {
      mesh.faces.row(f++) << int(q[0]), int(q[1]), int(q[2]);
      mesh.faces.row(f++) << int(q[0]), int(q[2]), int(q[3]);
    } else {
      mesh.faces.row(f++) << int(q[0]), int(q[1]), int(q[3]);
      mesh.faces.row(f++) << int(q[1]), int(q[2]), int(q[3]);
    }
  }
  if (mesh.empty())
    return fail(ErrorCode::ProcessingFailed, "mannequin: the level set produced no surface");
  if (signedVolume(mesh) < 0.0) mesh.faces.col(1).swap(mesh.faces.col(2));
  st.triangulateSeconds = seconds(meshStart);
  const ValidationReport report = validateMesh(mesh);
  st.meshSeconds = seconds(meshStart);
  if (progress) progress("mannequin: mesh", 1.0);
  if (!report.closed || !report.orientationConsistent || report.components != 1)
    return fail(ErrorCode::ProcessingFailed,
                fmt::format("mannequin mesh at {} mm is not one closed oriented surface ({} "
                            "components, {} boundary and {} non-manifold edges): the "
                            "measurements detach a part or make one thinner than the voxel "
                            "size; try a finer --resolution or check the measurements",
                            h, report.components, report.boundaryEdges, report.nonManifoldEdges));
  if (stats) *stats = st;
  return mesh;
}

}  // namespace exofit::mannequin
