// SPDX-License-Identifier: GPL-3.0-or-later
// Exact-position vertex welding (internal to io): STL stores every triangle with its own three
// corners, so shared vertices must be found again. Only bit-identical float positions are one
// vertex (−0 and +0 count as equal); no tolerance, so distinct vertices are never merged.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace exofit::io::detail {

class ExactVertexWelder {
 public:
  // `expectedVertices` sizes the table (it grows when exceeded).
  explicit ExactVertexWelder(size_t expectedVertices);

  // Index of the vertex at (x, y, z), appended when the position is new.
  uint32_t add(float x, float y, float z);

  // Number of distinct positions so far.
  size_t size() const { return xyz_.size() / 3; }

  // The distinct positions in order of first appearance, x y z per vertex.
  const std::vector<float>& positions() const { return xyz_; }

 private:
  // The key bits live in the slot, so a probe touches one cache line instead of two.
  struct Slot {
    uint32_t x = 0, y = 0, z = 0;
    uint32_t index = 0;  // vertex index + 1; 0 marks an empty slot
  };

  void rehash(size_t capacity);
  size_t slotOf(uint32_t bx, uint32_t by, uint32_t bz) const;

  std::vector<float> xyz_;
  std::vector<Slot> slots_;
  size_t mask_ = 0;
};

}  // namespace exofit::io::detail
