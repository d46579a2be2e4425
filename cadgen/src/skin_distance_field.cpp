// SPDX-License-Identifier: GPL-3.0-or-later
#include <tbb/concurrent_unordered_map.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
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

// The packed layout (skin_surface.h).
constexpr std::size_t kSlots = std::size_t(kEdge) * kEdge * kEdge;
constexpr std::size_t kMaskWords = kSlots / 64;
using MaskWords = std::array<std::uint64_t, kMaskWords>;
constexpr std::size_t kMaskOffset = sizeof(double) + 3 * sizeof(std::int32_t);
constexpr std::size_t kHeadBytes = kMaskOffset + sizeof(MaskWords);

auto rank(const BlockKey& k) {
  return std::tuple(std::bit_cast<double>(k.spacingBits), k.i, k.j, k.k);
}

BlockKey packedKey(const char* head) {
  double spacing = 0.0;
  std::array<std::int32_t, 3> index{};
  std::memcpy(&spacing, head, sizeof(double));
  std::memcpy(index.data(), head + sizeof(double), sizeof(index));
  return BlockKey{std::bit_cast<std::uint64_t>(spacing), index[0], index[1], index[2]};
}

MaskWords packedMask(const char* head) {
  MaskWords mask{};
  std::memcpy(mask.data(), head + kMaskOffset, sizeof(mask));
  return mask;
}

std::size_t valueCount(const MaskWords& mask) {
  std::size_t n = 0;
  for (std::uint64_t w : mask) n += std::size_t(std::popcount(w));
  return n;
}

bool held(const MaskWords& mask, std::size_t slot) { return (mask[slot / 64] >> (slot % 64)) & 1u; }

// The value of a slot `held` says is there: values are in slot order, so its place is the
// number of held slots before it.
float packedValue(const char* head, const MaskWords& mask, std::size_t slot) {
  std::size_t at =
      std::size_t(std::popcount(mask[slot / 64] & ((std::uint64_t(1) << (slot % 64)) - 1)));
  for (std::size_t w = 0; w < slot / 64; ++w) at += std::size_t(std::popcount(mask[w]));
  float v = 0.0f;
  std::memcpy(&v, head + kHeadBytes + at * sizeof(float), sizeof(float));
  return v;
}

// The slots a packed block holds, into `values` (the others are left as they are).
void unpack(const char* head, std::array<float, kSlots>& values) {
  const MaskWords mask = packedMask(head);
  const char* v = head + kHeadBytes;
  for (std::size_t s = 0; s < kSlots; ++s)
    if (held(mask, s)) {
      std::memcpy(&values[s], v, sizeof(float));
      v += sizeof(float);
    }
}

void appendPacked(std::string& out, const BlockKey& key, const std::array<float, kSlots>& values) {
  MaskWords mask{};
  for (std::size_t s = 0; s < kSlots; ++s)
    if (!std::isnan(values[s])) mask[s / 64] |= std::uint64_t(1) << (s % 64);
  const double spacing = std::bit_cast<double>(key.spacingBits);
  const std::array<std::int32_t, 3> index = {key.i, key.j, key.k};
  out.append(reinterpret_cast<const char*>(&spacing), sizeof(spacing));
  out.append(reinterpret_cast<const char*>(index.data()), sizeof(index));
  out.append(reinterpret_cast<const char*>(mask.data()), sizeof(mask));
  for (std::size_t s = 0; s < kSlots; ++s)
    if (!std::isnan(values[s]))
      out.append(reinterpret_cast<const char*>(&values[s]), sizeof(float));
}

// Packed blocks taken whole from a file, looked up by an open-addressing table of their
// offsets; read-only once built.
struct PackedBlocks {
  static constexpr std::size_t kEmpty = std::numeric_limits<std::size_t>::max();
  struct Entry {
    BlockKey key{};
    std::size_t at = kEmpty;  // the block's head in `bytes`
  };
  std::string bytes;
  std::vector<Entry> table;        // capacity a power of two, at least twice the blocks
  std::vector<std::size_t> order;  // heads in the file's order (keys() ranks them)
  long long values = 0;

  static std::size_t hash(const BlockKey& key) { return BlockKeyHash{}(key); }
  const char* find(const BlockKey& key) const {
    if (table.empty()) return nullptr;
    const std::size_t mask = table.size() - 1;
    for (std::size_t h = hash(key) & mask;; h = (h + 1) & mask) {
      if (table[h].at == kEmpty) return nullptr;
      if (table[h].key == key) return bytes.data() + table[h].at;
    }
  }
  // Enters the block at `at` unless one of its key is there; false if it was.
  bool insert(const BlockKey& key, std::size_t at) {
    const std::size_t mask = table.size() - 1;
    for (std::size_t h = hash(key) & mask;; h = (h + 1) & mask) {
      if (table[h].at == kEmpty) {
        table[h] = {key, at};
        return true;
      }
      if (table[h].key == key) return false;
    }
  }
};

}  // namespace

struct SkinNodeStore::Impl {
  PackedBlocks packed;  // adopted from a file
  tbb::concurrent_unordered_map<BlockKey, std::unique_ptr<AtomicBlock>, BlockKeyHash> blocks;

  AtomicBlock& blockAt(const BlockKey& key) {
    if (auto it = blocks.find(key); it != blocks.end()) return *it->second;
    // Two threads may both get here; emplace keeps the first block and discards the other.
    return *blocks.emplace(key, std::make_unique<AtomicBlock>()).first->second;
  }

  // Whether the packed blocks hold (key, slot).
  bool packedHolds(const BlockKey& key, std::size_t slot) const {
    const char* head = packed.find(key);
    return head && held(packedMask(head), slot);
  }

  // Every key of either kind, ordered by rank, once.
  std::vector<BlockKey> keys() const {
    std::vector<BlockKey> out;
    out.reserve(packed.order.size() + blocks.size());
    for (std::size_t at : packed.order) out.push_back(packedKey(packed.bytes.data() + at));
    for (const auto& [key, block] : blocks)
      if (!packed.find(key)) out.push_back(key);
    std::sort(out.begin(), out.end(),
              [](const BlockKey& a, const BlockKey& b) { return rank(a) < rank(b); });
    return out;
  }

  // The values of `key`'s block, packed and new together.
  void merged(const BlockKey& key, std::array<float, kSlots>& values) const {
    values.fill(kNotComputed);
    if (const char* head = packed.find(key)) unpack(head, values);
    if (auto it = blocks.find(key); it != blocks.end())
      for (std::size_t s = 0; s < kSlots; ++s) {
        const float v = it->second->values[s].load(std::memory_order_relaxed);
        if (!std::isnan(v) && std::isnan(values[s])) values[s] = v;
      }
  }
};

SkinNodeStore::SkinNodeStore() : impl_(std::make_unique<Impl>()) {}
SkinNodeStore::~SkinNodeStore() = default;

std::optional<float> SkinNodeStore::find(double spacingMm, long long i, long long j,
                                         long long k) const {
  const auto at = locate(spacingMm, i, j, k);
  if (!at) return std::nullopt;
  const auto [key, slot] = *at;
  if (const char* head = impl_->packed.find(key)) {
    const MaskWords mask = packedMask(head);
    if (held(mask, std::size_t(slot))) return packedValue(head, mask, std::size_t(slot));
  }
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
  if (impl_->packedHolds(key, std::size_t(slot))) return;  // a value read back is kept
  impl_->blockAt(key).values[std::size_t(slot)].store(value, std::memory_order_relaxed);
  stored_.fetch_add(1, std::memory_order_relaxed);
}

void SkinNodeStore::forEachBlock(const std::function<void(const Block&)>& visit) const {
  Block b;
  for (const BlockKey& key : impl_->keys()) {
    b.spacingMm = std::bit_cast<double>(key.spacingBits);
    b.index = {key.i, key.j, key.k};
    impl_->merged(key, b.values);
    visit(b);
  }
}

long long SkinNodeStore::restore(const Block& b) {
  if (!(b.spacingMm > 0.0) || !std::isfinite(b.spacingMm)) return 0;
  const BlockKey key{std::bit_cast<std::uint64_t>(b.spacingMm), b.index[0], b.index[1], b.index[2]};
  long long added = 0;
  AtomicBlock* block = nullptr;
  for (std::size_t s = 0; s < b.values.size(); ++s) {
    if (std::isnan(b.values[s]) || impl_->packedHolds(key, s)) continue;
    if (!block) block = &impl_->blockAt(key);
    if (std::isnan(block->values[s].load(std::memory_order_relaxed))) {
      block->values[s].store(b.values[s], std::memory_order_relaxed);
      ++added;
    }
  }
  return added;
}

std::optional<long long> SkinNodeStore::adoptPacked(std::string bytes, std::size_t offset,
                                                    long long count) {
  if (offset > bytes.size() || count < 0) return std::nullopt;
  // The layout, checked whole before anything is taken.
  std::vector<std::size_t> heads;
  heads.reserve(std::size_t(std::min<long long>(count, (bytes.size() - offset) / kHeadBytes)));
  std::size_t at = offset;
  for (long long n = 0; n < count; ++n) {
    if (bytes.size() - at < kHeadBytes) return std::nullopt;
    const std::size_t values = valueCount(packedMask(bytes.data() + at));
    if ((bytes.size() - at - kHeadBytes) / sizeof(float) < values) return std::nullopt;
    for (std::size_t v = 0; v < values; ++v) {
      float x = 0.0f;
      std::memcpy(&x, bytes.data() + at + kHeadBytes + v * sizeof(float), sizeof(float));
      if (std::isnan(x)) return std::nullopt;
    }
    heads.push_back(at);
    at += kHeadBytes + values * sizeof(float);
  }
  if (at != bytes.size()) return std::nullopt;

  if (!impl_->packed.table.empty() || !impl_->blocks.empty()) {
    // A store that already holds values takes the blocks one by one.
    long long added = 0;
    Block b;
    for (std::size_t head : heads) {
      const BlockKey key = packedKey(bytes.data() + head);
      b.spacingMm = std::bit_cast<double>(key.spacingBits);
      b.index = {key.i, key.j, key.k};
      b.values.fill(kNotComputed);
      unpack(bytes.data() + head, b.values);
      added += restore(b);
    }
    return added;
  }
  PackedBlocks& p = impl_->packed;
  p.bytes = std::move(bytes);
  p.table.assign(std::bit_ceil(std::max<std::size_t>(2 * heads.size(), 2)), PackedBlocks::Entry{});
  p.order.clear();
  p.values = 0;
  for (std::size_t head : heads) {
    const BlockKey key = packedKey(p.bytes.data() + head);
    const double spacing = std::bit_cast<double>(key.spacingBits);
    if (!(spacing > 0.0) || !std::isfinite(spacing) || !p.insert(key, head)) continue;
    p.order.push_back(head);
    p.values += static_cast<long long>(valueCount(packedMask(p.bytes.data() + head)));
  }
  return p.values;
}

std::pair<std::string, long long> SkinNodeStore::pack() const {
  const PackedBlocks& p = impl_->packed;
  std::string out;
  out.reserve(p.bytes.size() + impl_->blocks.size() * (kHeadBytes + 64 * sizeof(float)));
  std::array<float, kSlots> values{};
  long long count = 0;
  for (const BlockKey& key : impl_->keys()) {
    ++count;
    const char* head = p.find(key);
    if (head && impl_->blocks.find(key) == impl_->blocks.end()) {
      // Untouched since it was read: its bytes as they are.
      out.append(head, kHeadBytes + valueCount(packedMask(head)) * sizeof(float));
      continue;
    }
    impl_->merged(key, values);
    appendPacked(out, key, values);
  }
  return {std::move(out), count};
}

void SkinNodeStore::swap(SkinNodeStore& other) noexcept {
  impl_.swap(other.impl_);
  const long long mine = stored_.load();
  stored_.store(other.stored_.load());
  other.stored_.store(mine);
}

long long SkinNodeStore::nodeCount() const {
  long long n = impl_->packed.values;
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

std::optional<double> SkinDistanceField::knownLowerBoundMm(const Eigen::Vector3d& p) const {
  std::array<long long, 3> g{};
  for (int a = 0; a < 3; ++a) {
    const double u = std::round(p[a] / spacing_);
    if (!(std::abs(u) < 1e15)) return std::nullopt;
    g[std::size_t(a)] = static_cast<long long>(u);
  }
  const Eigen::Vector3d at = spacing_ * Eigen::Vector3d(double(g[0]), double(g[1]), double(g[2]));
  float v = kNotComputed;
  const long long i = g[0] - first_[0], j = g[1] - first_[1], k = g[2] - first_[2];
  if (i >= 0 && j >= 0 && k >= 0 && i < nx_ && j < ny_ && k < nz_)
    v = values_[std::size_t((i * ny_ + j) * nz_ + k)].load(std::memory_order_relaxed);
  if (std::isnan(v))
    if (const std::optional<float> stored = skin_.nodes().find(spacing_, g[0], g[1], g[2]))
      v = *stored;
  if (std::isnan(v)) return std::nullopt;
  // The node's value is the exact distance rounded to float (a relative 6e-8); 1e-4 mm covers it.
  return double(v) - (p - at).norm() - 1e-4 - 1e-6 * std::abs(double(v));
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
