// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/implicit_mesher.h"

#include <fmt/format.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <limits>

namespace exofit::cadgen {

namespace {

using openvdb::Coord;
using LeafT = openvdb::FloatTree::LeafNodeType;
constexpr int kLeaf = 8;    // voxels per leaf edge (OpenVDB's FloatTree leaf)
constexpr int kBlock = 64;  // voxels per block edge of the first, coarser pass
constexpr double kBandVoxels = 3.0;  // half-width of the narrow band kept in the level set

int floorDiv(long long a, int b) { return static_cast<int>(std::floor(double(a) / b)); }

// Sparse sampling: a cube of `edge` voxels at `origin` cannot hold the zero set (nor a voxel of
// the narrow band) when all its corners have one sign and the smallest |f| exceeds the distance
// from the centre to a corner plus the band, times the Lipschitz bound.
struct CubeClass {
  bool near = true;
  bool inside = false;
};

class Sampler {
 public:
  Sampler(const ImplicitSolid& solid, double voxel, double band)
      : solid_(solid), voxel_(voxel), band_(band), box_(samplingBox(solid.boundsMm, voxel)) {}

  // The solid's value, or outside the sampling box L times the distance to the solid's bounds:
  // the 64³ blocks and their leaves reach up to 64 voxels past the bounds, and a skin-fitted
  // part's function is exact (uncached) there. The solid lies inside its bounds, so a value
  // above L·ρ still means no surface within ρ (the sparse classification stays conservative),
  // and it is positive, so no surface appears there.
  double at(const Coord& ijk) const {
    const Eigen::Vector3d p(ijk.x() * voxel_, ijk.y() * voxel_, ijk.z() * voxel_);
    if (!box_.contains(p))
      return solid_.lipschitz * std::sqrt(solid_.boundsMm.squaredExteriorDistance(p));
    evaluations_.fetch_add(1, std::memory_order_relaxed);
    return solid_.signedDistanceMm(p);
  }

  CubeClass classify(const Coord& origin, int edge) const {
    double minAbs = std::numeric_limits<double>::infinity();
    int negative = 0;
    for (int c = 0; c < 8; ++c) {
      const Coord corner =
          origin + Coord((c & 1) * edge, ((c >> 1) & 1) * edge, ((c >> 2) & 1) * edge);
      const double f = at(corner);
      minAbs = std::min(minAbs, std::abs(f));
      negative += f < 0.0;
    }
    const double reach = solid_.lipschitz * (std::sqrt(3.0) * 0.5 * edge * voxel_) + band_;
    if ((negative == 0 || negative == 8) && minAbs > reach) return {false, negative == 8};
    return {true, false};
  }

  long long evaluations() const { return evaluations_.load(); }

 private:
  const ImplicitSolid& solid_;
  double voxel_, band_;
  Eigen::AlignedBox3d box_;
  mutable std::atomic<long long> evaluations_{0};
};

std::vector<Coord> cubesIn(const Coord& lo, const Coord& hi, int edge) {
  std::vector<Coord> out;
  for (int x = floorDiv(lo.x(), edge) * edge; x <= hi.x(); x += edge)
    for (int y = floorDiv(lo.y(), edge) * edge; y <= hi.y(); y += edge)
      for (int z = floorDiv(lo.z(), edge) * edge; z <= hi.z(); z += edge) out.emplace_back(x, y, z);
  return out;
}

Mesh toMesh(const std::vector<openvdb::Vec3s>& points, const std::vector<openvdb::Vec3I>& tris,
            const std::vector<openvdb::Vec4I>& quads) {
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    m.vertices.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), points[i].z();
  m.faces.resize(static_cast<Eigen::Index>(tris.size() + 2 * quads.size()), 3);
  Eigen::Index row = 0;
  for (const auto& t : tris) m.faces.row(row++) << int(t[0]), int(t[1]), int(t[2]);
  auto dist2 = [&](unsigned a, unsigned b) { return (points[a] - points[b]).lengthSqr(); };
  for (const auto& q : quads) {
    // The shorter diagonal gives the better pair of triangles on a curved surface.
    if (dist2(q[0], q[2]) <= dist2(q[1], q[3])) {
      m.faces.row(row++) << int(q[0]), int(q[1]), int(q[2]);
      m.faces.row(row++) << int(q[0]), int(q[2]), int(q[3]);
    } else {
      m.faces.row(row++) << int(q[0]), int(q[1]), int(q[3]);
      m.faces.row(row++) << int(q[1]), int(q[2]), int(q[3]);
    }
  }
  return m;
}

}  // namespace

Eigen::AlignedBox3d samplingBox(const Eigen::AlignedBox3d& boundsMm, double voxelMm) {
  Eigen::AlignedBox3d box = boundsMm;
  box.min().array() -= kBandVoxels * voxelMm + 2.0 * voxelMm;
  box.max().array() += kBandVoxels * voxelMm + 2.0 * voxelMm;
  return box;
}

Result<Mesh> meshImplicit(const ImplicitSolid& solid, const MeshingOptions& options,
                          MeshingReport* report) {
  const double h = options.voxelMm;
  if (!(h > 0.0) || !std::isfinite(h))
    return fail(ErrorCode::InvalidArgument, fmt::format("voxel size {} mm must be > 0", h));
  if (solid.boundsMm.isEmpty() || !solid.boundsMm.min().allFinite() ||
      !solid.boundsMm.max().allFinite())
    return fail(ErrorCode::InvalidArgument, "the solid's bounding box is empty or not finite");
  if (!solid.signedDistanceMm)
    return fail(ErrorCode::InvalidArgument, "the solid has no distance function");
  const Eigen::Vector3d extent = solid.boundsMm.sizes() / h;
  const double dense = (extent.array() + 8.0).prod();
  if (dense > 64.0 * double(options.maxVoxels))
    return fail(ErrorCode::InvalidArgument,
                fmt::format("a {:.0f} × {:.0f} × {:.0f} mm part at {} mm voxels is too large to "
                            "sample; use a coarser voxel size",
                            solid.boundsMm.sizes().x(), solid.boundsMm.sizes().y(),
                            solid.boundsMm.sizes().z(), h));
  openvdb::initialize();

  const double band = kBandVoxels * h;
  Sampler sampler(solid, h, band);
  // The voxels to sample: the bounds and the narrow band around them.
  const int pad = static_cast<int>(kBandVoxels);
  const Coord lo(int(std::floor(solid.boundsMm.min().x() / h)) - pad,
                 int(std::floor(solid.boundsMm.min().y() / h)) - pad,
                 int(std::floor(solid.boundsMm.min().z() / h)) - pad);
  const Coord hi(int(std::ceil(solid.boundsMm.max().x() / h)) + pad,
                 int(std::ceil(solid.boundsMm.max().y() / h)) + pad,
                 int(std::ceil(solid.boundsMm.max().z() / h)) + pad);

  // Pass 1: 64³-voxel blocks. Pass 2: the 8³ leaves of near blocks. Pass 3: voxels of near leaves.
  const std::vector<Coord> blocks = cubesIn(lo, hi, kBlock);
  std::vector<CubeClass> blockClass(blocks.size());
  tbb::parallel_for(std::size_t(0), blocks.size(),
                    [&](std::size_t i) { blockClass[i] = sampler.classify(blocks[i], kBlock); });
  std::vector<Coord> leaves, insideLeaves;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const int n = kBlock / kLeaf;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c) {
          const Coord leaf = blocks[i] + Coord(a * kLeaf, b * kLeaf, c * kLeaf);
          if (blockClass[i].near)
            leaves.push_back(leaf);
          else if (blockClass[i].inside)
            insideLeaves.push_back(leaf);
        }
  }
  std::vector<CubeClass> leafClass(leaves.size());
  tbb::parallel_for(std::size_t(0), leaves.size(),
                    [&](std::size_t i) { leafClass[i] = sampler.classify(leaves[i], kLeaf); });
  std::vector<Coord> nearLeaves;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    if (leafClass[i].near)
      nearLeaves.push_back(leaves[i]);
    else if (leafClass[i].inside)
      insideLeaves.push_back(leaves[i]);
  }
  if (double(nearLeaves.size()) * kLeaf * kLeaf * kLeaf > double(options.maxVoxels))
    return fail(ErrorCode::InvalidArgument,
                fmt::format("the part needs {} voxels near its surface at {} mm, more than the "
                            "limit of {}; use a coarser voxel size",
                            nearLeaves.size() * 512, h, options.maxVoxels));

  std::vector<std::unique_ptr<LeafT>> built(nearLeaves.size());
  const float bg = float(band);
  tbb::parallel_for(std::size_t(0), nearLeaves.size(), [&](std::size_t i) {
    // Pass 4 inside the leaf: its eight 4³-voxel octants, sampled only when near the surface.
    const Coord origin = nearLeaves[i];
    double corner[3][3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          corner[a][b][c] = sampler.at(origin + Coord(4 * a, 4 * b, 4 * c));
    const double reach = solid.lipschitz * std::sqrt(3.0) * 2.0 * h + band;
    auto leaf = std::make_unique<LeafT>(origin, bg, false);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) {
          double minAbs = std::numeric_limits<double>::infinity();
          int negative = 0;
          for (int e = 0; e < 8; ++e) {
            const double f = corner[a + (e & 1)][b + ((e >> 1) & 1)][c + ((e >> 2) & 1)];
            minAbs = std::min(minAbs, std::abs(f));
            negative += f < 0.0;
          }
          const bool far = (negative == 0 || negative == 8) && minAbs > reach;
          for (int x = 0; x < 4; ++x)
            for (int y = 0; y < 4; ++y)
              for (int z = 0; z < 4; ++z) {
                const Coord ijk = origin + Coord(4 * a + x, 4 * b + y, 4 * c + z);
                if (far) {
                  leaf->setValueOff(ijk, negative == 8 ? -bg : bg);
                  continue;
                }
                const float v = float(std::clamp(sampler.at(ijk), -double(bg), double(bg)));
                if (std::abs(v) < bg)
                  leaf->setValueOn(ijk, v);
                else
                  leaf->setValueOff(ijk, v);
              }
        }
    built[i] = std::move(leaf);
  });

  auto grid = openvdb::FloatGrid::create(bg);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  for (const Coord& c : insideLeaves) grid->tree().addTile(1, c, -bg, false);
  for (auto& leaf : built) grid->tree().addLeaf(leaf.release());

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0, options.adaptivity);
  MeshingReport r;
  r.functionEvaluations = sampler.evaluations();
  r.nearLeaves = static_cast<long long>(nearLeaves.size());
  if (tris.empty() && quads.empty()) {
    if (report) *report = r;
    return fail(ErrorCode::ProcessingFailed,
                fmt::format("the solid has no surface at {} mm voxels (empty or thinner than a "
                            "voxel)",
                            h));
  }
  Result<Mesh> repaired = repairSolid(toMesh(points, tris, quads), options.repair, &r.repair);
  if (report) *report = r;
  return repaired;
}

}  // namespace exofit::cadgen
