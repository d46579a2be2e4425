// SPDX-License-Identifier: GPL-3.0-or-later
#include <tbb/concurrent_unordered_map.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include "exofit/cadgen/skin_surface.h"

namespace exofit::cadgen {

namespace {

constexpr int kEdge = SkinNodeStore::kBlockEdge;
constexpr float kNotComputed = std::numeric_limits<float>::quiet_NaN();

struct BlockKey {
  std::uint64_t spacingBits;  // the spacing's double, bit for bit
  std::int32_t i, j, k;
  bool operator==(const BlockKey&) const = default;
};

struct BlockKeyHash {
  std::size_t operator()(const BlockKey& b) const {
    std::uint64_t h = b.spacingBits * 0x9E3779B97F4A7C15ull;
    for (std::int32_t v : {b.i, b.j, b.k})
      h = (h ^ std::uint32_t(v)) * 0x100000001B3ull + (h >> 29);
    return std::size_t(h);
  }
};

struct AtomicBlock {
  std::array<std::atomic<float>, kEdge * kEdge * kEdge> values;
  AtomicBlock() {
    for (std::atomic<float>& v : values) v.store(kNotComputed, std::memory_order_relaxed);
  }
};

long long floorDiv(long long a, long long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The block holding node (i, j, k) and the node's slot in it; nullopt for a node whose block
// index does not fit the file's int32 (a point kilometres from the origin), which is then
// neither looked up nor stored.
std::optional<std::pair<BlockKey, int>> locate(double spacing, long long i, long long j,
                                               long long k) {
  const long long bi = floorDiv(i, kEdge), bj = floorDiv(j, kEdge), bk = floorDiv(k, kEdge);
  constexpr long long kMax = std::numeric_limits<std::int32_t>::max();
  if (std::max({std::abs(bi), std::abs(bj), std::abs(bk)}) >= kMax) return std::nullopt;
  const int slot = int(((i - bi * kEdge) * kEdge + (j - bj * kEdge)) * kEdge + (k - bk * kEdge));
  return std::pair{BlockKey{std::bit_cast<std::uint64_t>(spacing), std::int32_t(bi),
                            std::int32_t(bj), std::int32_t(bk)},
                   slot};
}

}  // namespace

struct SkinNodeStore::Impl {
  tbb::concurrent_unordered_map<BlockKey, std::unique_ptr<AtomicBlock>, BlockKeyHash> blocks;

  AtomicBlock& blockAt(const BlockKey& key) {
    if (auto it = blocks.find(key); it != blocks.end()) return *it->second;
    // Two threads may both get here; emplace keeps the first block and discards the other.
    return *blocks.emplace(key, std::make_unique<AtomicBlock>()).first->second;
  }
};

SkinNodeStore::SkinNodeStore() : impl_(std::make_unique<Impl>()) {}
SkinNodeStore::~SkinNodeStore() = default;

std::optional<float> SkinNodeStore::find(double spacingMm, long long i, long long j,
                                         long long k) const {
  const auto at = locate(spacingMm, i, j, k);
  if (!at) return std::nullopt;
  const auto [key, slot] = *at;
  const auto it = impl_->blocks.find(key);
  if (it == impl_->blocks.end()) return std::nullopt;
  const float v = it->second->values[std::size_t(slot)].load(std::memory_order_relaxed);
  if (std::isnan(v)) return std::nullopt;
  return v;
}

void SkinNodeStore::store(double spacingMm, long long i, long long j, long long k, float value) {
  const auto at = locate(spacingMm, i, j, k);
  if (std::isnan(value) || !at) return;
  const auto [key, slot] = *at;
  impl_->blockAt(key).values[std::size_t(slot)].store(value, std::memory_order_relaxed);
  stored_.fetch_add(1, std::memory_order_relaxed);
}

void SkinNodeStore::forEachBlock(const std::function<void(const Block&)>& visit) const {
  std::vector<std::pair<BlockKey, const AtomicBlock*>> order;
  order.reserve(impl_->blocks.size());
  for (const auto& [key, block] : impl_->blocks) order.emplace_back(key, block.get());
  const auto rank = [](const BlockKey& k) {
    return std::tuple(std::bit_cast<double>(k.spacingBits), k.i, k.j, k.k);
  };
  std::sort(order.begin(), order.end(),
            [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  Block b;
  for (const auto& [key, block] : order) {
    b.spacingMm = std::bit_cast<double>(key.spacingBits);
    b.index = {key.i, key.j, key.k};
    for (std::size_t s = 0; s < b.values.size(); ++s)
      b.values[s] = block->values[s].load(std::memory_order_relaxed);
    visit(b);
  }
}

long long SkinNodeStore::restore(const Block& b) {
  if (!(b.spacingMm > 0.0) || !std::isfinite(b.spacingMm)) return 0;
  AtomicBlock& block = impl_->blockAt(
      BlockKey{std::bit_cast<std::uint64_t>(b.spacingMm), b.index[0], b.index[1], b.index[2]});
  long long added = 0;
  for (std::size_t s = 0; s < b.values.size(); ++s)
    if (!std::isnan(b.values[s]) && std::isnan(block.values[s].load(std::memory_order_relaxed))) {
      block.values[s].store(b.values[s], std::memory_order_relaxed);
      ++added;
    }
  return added;
}

void SkinNodeStore::swap(SkinNodeStore& other) noexcept {
  impl_.swap(other.impl_);
  const long long mine = stored_.load();
  stored_.store(other.stored_.load());
  other.stored_.store(mine);
}

long long SkinNodeStore::nodeCount() const {
  long long n = 0;
  for (const auto& [key, block] : impl_->blocks)
    for (const std::atomic<float>& v : block->values)
      n += !std::isnan(v.load(std::memory_order_relaxed));
  return n;
}

SkinDistanceField::SkinDistanceField(const SkinSurface& skin, const Eigen::AlignedBox3d& boxMm,
                                     double spacingMm, double smoothingMm)
    : skin_(skin), spacing_(spacingMm), smoothing_(smoothingMm) {
  // The lattice is aligned to multiples of the spacing so that fields of neighbouring parts
  // agree node for node.
  // A box too large for the lattice at this spacing gets a coarser one (memory ≤ 256 MB).
  while ((boxMm.sizes() / spacing_).array().ceil().prod() > 64e6) spacing_ *= 1.25;
  spacingMm = spacing_;
  // Node (i, j, k) of this lattice is node first_ + (i, j, k) of the skin's global lattice at
  // this spacing, at spacing × that global index: the same point, to the bit, in every part's
  // field, so the skin's node store serves them all.
  std::array<long long, 3> last{};
  for (int a = 0; a < 3; ++a) {
    first_[std::size_t(a)] = static_cast<long long>(std::floor(boxMm.min()[a] / spacingMm));
    last[std::size_t(a)] = static_cast<long long>(std::ceil(boxMm.max()[a] / spacingMm));
  }
  origin_ = spacingMm * Eigen::Vector3d(double(first_[0]), double(first_[1]), double(first_[2]));
  nx_ = last[0] - first_[0] + 1;
  ny_ = last[1] - first_[1] + 1;
  nz_ = last[2] - first_[2] + 1;
  const long long n = nx_ * ny_ * nz_;
  values_ = std::make_unique<std::atomic<float>[]>(static_cast<std::size_t>(n));
  for (long long i = 0; i < n; ++i)
    values_[std::size_t(i)].store(std::numeric_limits<float>::quiet_NaN(),
                                  std::memory_order_relaxed);
  if (smoothing_ > 0.0) {
    // Half the averaging scale is fine enough for a normal averaged over it, and an eighth of
    // the nodes of a 1 mm lattice for an averaging scale of 4 mm.
    const double coarseSpacing = std::max(spacing_, 0.5 * smoothing_);
    Eigen::AlignedBox3d grown = boxMm;
    grown.min().array() -= smoothing_ + coarseSpacing;
    grown.max().array() += smoothing_ + coarseSpacing;
    coarse_ = std::make_unique<SkinDistanceField>(skin, grown, coarseSpacing, 0.0);
  }
}

SkinDistanceField::~SkinDistanceField() = default;

double SkinDistanceField::node(long long i, long long j, long long k) const {
  std::atomic<float>& slot = values_[std::size_t((i * ny_ + j) * nz_ + k)];
  float v = slot.load(std::memory_order_relaxed);
  if (std::isnan(v)) {
    const long long gi = first_[0] + i, gj = first_[1] + j, gk = first_[2] + k;
    SkinNodeStore& store = skin_.nodes();
    if (const std::optional<float> stored = store.find(spacing_, gi, gj, gk)) {
      v = *stored;
    } else {
      queries_.fetch_add(1, std::memory_order_relaxed);
      v = float(
          skin_.signedDistanceMm(spacing_ * Eigen::Vector3d(double(gi), double(gj), double(gk))));
      store.store(spacing_, gi, gj, gk, v);
    }
    slot.store(v, std::memory_order_relaxed);
  }
  return v;
}

std::optional<SkinDistanceField::Cell> SkinDistanceField::cellOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = (p - origin_) / spacing_;
  const long long i = static_cast<long long>(std::floor(u.x()));
  const long long j = static_cast<long long>(std::floor(u.y()));
  const long long k = static_cast<long long>(std::floor(u.z()));
  if (i < 0 || j < 0 || k < 0 || i + 1 >= nx_ || j + 1 >= ny_ || k + 1 >= nz_) return std::nullopt;
  return Cell{i, j, k, u - Eigen::Vector3d(double(i), double(j), double(k))};
}

double SkinDistanceField::signedDistanceMm(const Eigen::Vector3d& p) const {
  const std::optional<Cell> cell = cellOf(p);
  if (!cell) {
    queries_.fetch_add(1, std::memory_order_relaxed);
    return skin_.signedDistanceMm(p);
  }
  const auto [i, j, k, t] = *cell;
  // Trilinear, reading only the nodes of non-zero weight: a point on a node (the corners the
  // mesher classifies its blocks and leaves by, 8 voxels apart) costs one node, not eight.
  double value = 0.0;
  for (int a = 0; a < 2; ++a) {
    const double wa = a ? t[0] : 1.0 - t[0];
    if (wa == 0.0) continue;
    for (int b = 0; b < 2; ++b) {
      const double wb = b ? t[1] : 1.0 - t[1];
      if (wb == 0.0) continue;
      for (int e = 0; e < 2; ++e) {
        const double we = e ? t[2] : 1.0 - t[2];
        if (we == 0.0) continue;
        value += wa * wb * we * node(i + a, j + b, k + e);
      }
    }
  }
  return value;
}

std::pair<double, Eigen::Vector3d> SkinDistanceField::distanceAndGradient(
    const Eigen::Vector3d& p) const {
  const std::optional<Cell> cell = cellOf(p);
  if (!cell) {
    queries_.fetch_add(1, std::memory_order_relaxed);
    const auto [d, q] = skin_.signedDistanceAndClosestMm(p);
    const Eigen::Vector3d g = (p - q).norm() > 1e-12
                                  ? Eigen::Vector3d((p - q).normalized() * (d < 0 ? -1.0 : 1.0))
                                  : Eigen::Vector3d::UnitZ();
    return {d, g};
  }
  const long long i = cell->i, j = cell->j, k = cell->k;
  const double x = cell->t.x(), y = cell->t.y(), z = cell->t.z();
  double c[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int e = 0; e < 2; ++e) c[a][b][e] = node(i + a, j + b, k + e);
  auto lerp = [](double lo, double hi, double t) { return lo + (hi - lo) * t; };
  // Trilinear value and its exact derivative inside the cell.
  const double c00 = lerp(c[0][0][0], c[1][0][0], x), c10 = lerp(c[0][1][0], c[1][1][0], x);
  const double c01 = lerp(c[0][0][1], c[1][0][1], x), c11 = lerp(c[0][1][1], c[1][1][1], x);
  const double c0 = lerp(c00, c10, y), c1 = lerp(c01, c11, y);
  const double value = lerp(c0, c1, z);
  const double dx = lerp(lerp(c[1][0][0] - c[0][0][0], c[1][1][0] - c[0][1][0], y),
                         lerp(c[1][0][1] - c[0][0][1], c[1][1][1] - c[0][1][1], y), z);
  const double dy = lerp(c10 - c00, c11 - c01, z);
  const double dz = c1 - c0;
  return {value, Eigen::Vector3d(dx, dy, dz) / spacing_};
}

Eigen::Vector3d SkinDistanceField::footprintMm(const Eigen::Vector3d& p) const {
  const auto [d, g] = distanceAndGradient(p);
  const double len = g.norm();
  return len > 1e-9 ? Eigen::Vector3d(p - d * g / len) : p;
}

Eigen::Vector3d SkinDistanceField::smoothFootprintMm(const Eigen::Vector3d& p, double d) const {
  if (!coarse_) return footprintMm(p);
  Eigen::Vector3d n;
  for (int k = 0; k < 3; ++k)
    n[k] = coarse_->signedDistanceMm(p + smoothing_ * Eigen::Vector3d::Unit(k)) -
           coarse_->signedDistanceMm(p - smoothing_ * Eigen::Vector3d::Unit(k));
  const double len = n.norm();
  return len > 1e-9 ? Eigen::Vector3d(p - d * n / len) : footprintMm(p);
}

}  // namespace exofit::cadgen
