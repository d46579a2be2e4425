// SPDX-License-Identifier: GPL-3.0-or-later
#include "vertex_welder.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace exofit::io::detail {

namespace {

uint32_t bitsOf(float f) {
  if (f == 0.0f) f = 0.0f;  // −0 and +0 are the same position
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

uint64_t mix(uint32_t bx, uint32_t by, uint32_t bz) {
  uint64_t h = bx * 0x9E3779B97F4A7C15ull;
  h ^= (by + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  h ^= (bz + 0x85EBCA77C2B2AE63ull) * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ull;
  return h ^ (h >> 32);
}

}  // namespace

ExactVertexWelder::ExactVertexWelder(size_t expectedVertices) {
  xyz_.reserve(expectedVertices * 3);
  rehash(std::bit_ceil(std::max<size_t>(16, expectedVertices * 2)));
}

size_t ExactVertexWelder::slotOf(uint32_t bx, uint32_t by, uint32_t bz) const {
  // Linear probing; the table is kept at most half full.
  size_t s = mix(bx, by, bz) & mask_;
  while (slots_[s].index != 0 && (slots_[s].x != bx || slots_[s].y != by || slots_[s].z != bz))
    s = (s + 1) & mask_;
  return s;
}

void ExactVertexWelder::rehash(size_t capacity) {
  std::vector<Slot> old(capacity);
  old.swap(slots_);
  mask_ = capacity - 1;
  for (const Slot& e : old)
    if (e.index != 0) slots_[slotOf(e.x, e.y, e.z)] = e;
}

uint32_t ExactVertexWelder::add(float x, float y, float z) {
  const uint32_t bx = bitsOf(x), by = bitsOf(y), bz = bitsOf(z);
  const size_t s = slotOf(bx, by, bz);
  if (slots_[s].index != 0) return slots_[s].index - 1;
  const auto index = static_cast<uint32_t>(size());
  xyz_.insert(xyz_.end(), {x == 0.0f ? 0.0f : x, y == 0.0f ? 0.0f : y, z == 0.0f ? 0.0f : z});
  slots_[s] = Slot{bx, by, bz, index + 1};
  if (2 * size() > slots_.size()) rehash(slots_.size() * 2);
  return index;
}

}  // namespace exofit::io::detail
