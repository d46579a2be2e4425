// SPDX-License-Identifier: GPL-3.0-or-later
// The subject's skin as a closed surface for distance queries. A scan has holes (occlusions,
// crop edges) and may carry debris; parts are offsets of the skin, so the skin must be closed to
// say which side is the body. Holes are filled (CGAL triangulate-refine-fair), or the scan is
// wrapped (CGAL alpha_wrap_3) when filling does not give a valid solid; where the scan had
// skin, the closed surface stays within a measured distance of it.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit::cadgen {

// How the scan is closed.
enum class SkinClosure {
  Auto,       // keep a closed scan; else fill holes; alpha-wrap when that is no valid solid
  FillFirst,  // as Auto, but crossing faces left after the filling are repaired before the
              // wrap is considered (the caller rebuilds on the wrap when parts fail on it)
  FillHoles,  // fill every hole and repair crossings; fail when that is not a valid solid
  AlphaWrap,  // fill, then always wrap
};

struct SkinSurfaceOptions {
  SkinClosure closure = SkinClosure::Auto;
  double fairRimMaxMm = 400.0;          // holes with a longer rim are filled refined but not faired
  double alphaRadiusMm = 2.5;           // alpha wrap: radius of the carving ball (not squared)
  double wrapOffsetMm = 0.1;            // alpha wrap: how far outside the scan the wrap stays
  double minPieceAreaFraction = 0.01;   // drop scan pieces with less area than this × the largest
  long long deviationSamples = 200000;  // scan vertices sampled to measure the closed surface
};

// How the skin was made and how far it lies from the scan.
struct SkinReport {
  std::string method = {};  // "closed scan", "holes filled", "alpha wrap"
  int holesFilled = 0;
  int crossingsRepaired = 0;  // pairs of crossing faces removed and refilled after the filling
  double filledRimMm = 0.0;  // total rim length of the filled holes
  int piecesDropped = 0;     // small disconnected scan pieces removed
  long long faces = 0;
  double deviationP95Mm = 0.0;  // distance from scan vertices to the closed skin: p95
  double deviationMaxMm = 0.0;  // … and maximum
};

// The skin's signed distances at the nodes of the lattices SkinDistanceField reads (node =
// spacing × an integer index, the same lattice for every part): one store per skin, shared by
// the fields of all its parts, so that a node two parts both need is asked of the skin once;
// pipeline keeps it between runs, so that a re-run after a landmark override asks the skin only
// for nodes no earlier run needed. Values are the skin's own (as float), so a part built from
// stored values is bit-identical to one built from fresh queries. find and store are
// thread-safe; forEachBlock, restore, adoptPacked and pack must not run while parts are built.
//
// The packed form of a block (the node file's, docs/formats.md): its spacing (float64), index
// (3 × int32), a mask of the slots that hold a value (8 × uint64, bit s of word s / 64), then
// those values (float32) in slot order; blocks one after another.
class SkinNodeStore {
 public:
  static constexpr int kBlockEdge = 8;  // nodes per block edge
  // Every slot "not computed" (NaN), so a block only holds the values put in it.
  static constexpr std::array<float, kBlockEdge * kBlockEdge * kBlockEdge> notComputed() {
    std::array<float, kBlockEdge * kBlockEdge * kBlockEdge> a{};
    a.fill(std::numeric_limits<float>::quiet_NaN());
    return a;
  }
  struct Block {
    double spacingMm = 0.0;
    std::array<std::int32_t, 3> index = {};  // holds nodes index·8 … index·8 + 7 on each axis
    std::array<float, kBlockEdge* kBlockEdge* kBlockEdge> values = notComputed();  // NaN: none
  };

  SkinNodeStore();
  ~SkinNodeStore();
  SkinNodeStore(const SkinNodeStore&) = delete;
  SkinNodeStore& operator=(const SkinNodeStore&) = delete;

  // The stored distance at node (i, j, k) of the lattice of this spacing; nullopt if none.
  std::optional<float> find(double spacingMm, long long i, long long j, long long k) const;
  void store(double spacingMm, long long i, long long j, long long k, float value);
  // Calls `visit` with every block, ordered by spacing and index (equal stores give equal
  // files), one at a time.
  void forEachBlock(const std::function<void(const Block&)>& visit) const;
  // Adds the computed values of `block` (a value already held is kept); returns how many it
  // added.
  long long restore(const Block& block);
  // Takes `count` packed blocks, `bytes` from `offset` on, as they are: find reads their values
  // in place and pack copies them back, so a store read from a file costs the file's bytes, not
  // a decoded block per slot (these blocks are 7 % full). A block of a bad spacing or one
  // already held is left out. nullopt, and nothing taken, when the bytes are not exactly
  // `count` packed blocks or a value is NaN; else the number of values added.
  std::optional<long long> adoptPacked(std::string bytes, std::size_t offset, long long count);
  // Every block packed, ordered by spacing and index (equal stores give equal bytes), and the
  // number of blocks.
  std::pair<std::string, long long> pack() const;
  // Exchanges the values (and the count of values added by store()) with `other`: a store
  // read on another thread joins its skin in one step.
  void swap(SkinNodeStore& other) noexcept;
  long long nodeCount() const;                              // values held
  long long storedSince() const { return stored_.load(); }  // values added by store()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<long long> stored_{0};
};

// A closed, outward skin with exact distance queries (CGAL AABB tree; sign from angle-weighted
// pseudo-normals, exact for closed manifold surfaces). Thread-safe for queries.
class SkinSurface {
 public:
  ~SkinSurface();
  SkinSurface(SkinSurface&&) noexcept;
  SkinSurface& operator=(SkinSurface&&) noexcept;

  // Signed distance to the skin, mm: negative inside the body.
  double signedDistanceMm(const Eigen::Vector3d& pointMm) const;
  // The skin point nearest to `pointMm`.
  Eigen::Vector3d closestPointMm(const Eigen::Vector3d& pointMm) const;
  // Both from one closest-point search: {signedDistanceMm(p), closestPointMm(p)}.
  std::pair<double, Eigen::Vector3d> signedDistanceAndClosestMm(
      const Eigen::Vector3d& pointMm) const;
  // Distance along the unit `direction` from `originMm` to the first skin crossing; nullopt
  // when the ray meets no skin.
  std::optional<double> rayHitMm(const Eigen::Vector3d& originMm,
                                 const Eigen::Vector3d& direction) const;
  const Mesh& mesh() const;  // the closed skin, mm
  const SkinReport& report() const;
  // The distances at lattice nodes computed so far for this skin (a cache: filled while parts
  // are built, even through a const skin).
  SkinNodeStore& nodes() const;

  struct Impl;

 private:
  explicit SkinSurface(std::unique_ptr<Impl> impl);
  friend Result<SkinSurface> buildSkinSurface(const Mesh&, const SkinSurfaceOptions&);
  friend Result<SkinSurface> skinSurfaceFromClosedMesh(Mesh, SkinReport);
  std::unique_ptr<Impl> impl_;
};

// Closes `scan` (mm) into a skin. Errors: TooFewElements (nothing usable), ProcessingFailed
// (FillHoles could not close the scan, or the wrap failed), naming the cause.
Result<SkinSurface> buildSkinSurface(const Mesh& scan, const SkinSurfaceOptions& options = {});

// A skin from a surface buildSkinSurface closed earlier (its mesh() and report(), e.g. read
// back from a cache): only the query structures are rebuilt, so every distance is the same as
// on the original. The mesh must be closed and outward; only its indices are checked here.
// Errors: InvalidArgument (no faces, or a face naming a vertex that does not exist).
Result<SkinSurface> skinSurfaceFromClosedMesh(Mesh closedMm, SkinReport report);

// The skin's signed distance on a lattice over a box, computed on first use and interpolated
// trilinearly: a part samples its distance function millions of times, the lattice asks the
// skin once per node. Away from the skin's exterior medial axis the interpolation error is
// ≈ spacing²/(8·radius of curvature) (0.004 mm at 1 mm spacing on a 30 mm wrist). Thread-safe.
class SkinDistanceField {
 public:
  // A lattice over `boxMm`; a box with more than 64 M nodes at `spacingMm` gets a coarser
  // spacing (see spacingMm()).
  // `smoothingMm` > 0 also keeps a companion lattice, spaced at half the smoothing scale, over
  // the box grown by it, from which smoothFootprintMm reads the normal averaged over
  // ±smoothingMm.
  SkinDistanceField(const SkinSurface& skin, const Eigen::AlignedBox3d& boxMm,
                    double spacingMm = 1.0, double smoothingMm = 4.0);
  ~SkinDistanceField();

  // Interpolated signed distance; exact (uncached) outside the box.
  double signedDistanceMm(const Eigen::Vector3d& pointMm) const;
  // The interpolated distance and its gradient (unit length up to interpolation error).
  std::pair<double, Eigen::Vector3d> distanceAndGradient(const Eigen::Vector3d& pointMm) const;
  // Where the point projects onto the skin along the distance gradient: p − d·∇d/|∇d|. A
  // region evaluated there is a footprint on the skin extruded along its normals, so a shell's
  // rim meets its faces at right angles whatever the region's shape.
  Eigen::Vector3d footprintMm(const Eigen::Vector3d& pointMm) const;
  // The footprint p − d·n̄ of a point at skin distance `d`, n̄ the skin normal averaged over
  // ±smoothingMm (central differences of the companion lattice's distance). Unlike
  // footprintMm it is continuous across the lattice's cells and does not swing with the noise of
  // a rough scan, so an outline carried out along it gives a smooth rim (docs/cadgen.md). Falls
  // back to footprintMm without a companion lattice or where n̄ vanishes.
  Eigen::Vector3d smoothFootprintMm(const Eigen::Vector3d& pointMm, double d) const;
  long long exactQueries() const {
    return queries_.load() + (coarse_ ? coarse_->exactQueries() : 0);
  }
  double spacingMm() const { return spacing_; }
  // A lower bound on the skin's exact signed distance at `pointMm`, from a node value already
  // known (this field's or its skin's store; nothing is asked of the skin): the nearest node's
  // value less its distance from the point, since a signed distance changes by no more than the
  // distance moved. nullopt when that node's value is not known.
  std::optional<double> knownLowerBoundMm(const Eigen::Vector3d& pointMm) const;

 private:
  // The lattice cell holding a point (its lowest node and the point's fraction across it);
  // nullopt outside the lattice.
  struct Cell {
    long long i, j, k;
    Eigen::Vector3d t;
  };
  std::optional<Cell> cellOf(const Eigen::Vector3d& pointMm) const;
  double node(long long i, long long j, long long k) const;
  const SkinSurface& skin_;
  Eigen::Vector3d origin_ = {};          // = spacing_ × first_
  std::array<long long, 3> first_ = {};  // the lattice's lowest node, in global node indices
  double spacing_;
  long long nx_, ny_, nz_;
  std::unique_ptr<std::atomic<float>[]> values_;
  double smoothing_ = 0.0;
  std::unique_ptr<SkinDistanceField> coarse_;
  mutable std::atomic<long long> queries_{0};
};

}  // namespace exofit::cadgen
