// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/low_discrepancy.h"

#include <array>
#include <bit>
#include <cassert>
#include <cstdint>
#include <vector>

namespace exofit::workspace {

namespace {

// Joe & Kuo, "Constructing Sobol sequences with better two-dimensional projections" (2008),
// new-joe-kuo-6.21201, dimensions 2–8: degree s, coefficients a, initial m_1…m_s.
struct Primitive {
  int s;
  unsigned a;
  std::array<uint32_t, 5> m;
};
constexpr std::array<Primitive, 7> kJoeKuo{{{1, 0, {1}},
                                            {2, 1, {1, 3}},
                                            {3, 1, {1, 3, 1}},
                                            {3, 2, {1, 1, 1}},
                                            {4, 1, {1, 1, 3, 3}},
                                            {4, 4, {1, 3, 5, 13}},
                                            {5, 2, {1, 1, 5, 5, 17}}}};
constexpr std::array<int, 8> kPrimes{2, 3, 5, 7, 11, 13, 17, 19};
constexpr int kBits = 32;

// Direction numbers v_k = m_k · 2^(32−k) of one dimension (dimension 0: m_k = 1).
std::array<uint32_t, kBits> directions(int dimension) {
  std::array<uint32_t, kBits> v{};
  if (dimension == 0) {
    for (int k = 0; k < kBits; ++k) v[k] = 1u << (kBits - 1 - k);
    return v;
  }
  const Primitive& p = kJoeKuo[static_cast<size_t>(dimension - 1)];
  for (int k = 0; k < p.s; ++k) v[k] = p.m[static_cast<size_t>(k)] << (kBits - 1 - k);
  for (int k = p.s; k < kBits; ++k) {
    v[k] = v[k - p.s] ^ (v[k - p.s] >> p.s);
    for (int j = 1; j < p.s; ++j)
      if ((p.a >> (p.s - 1 - j)) & 1u) v[k] ^= v[k - j];
  }
  return v;
}

double radicalInverse(long index, int base) {
  double result = 0.0, scale = 1.0 / base;
  for (long i = index; i > 0; i /= base, scale /= base)
    result += static_cast<double>(i % base) * scale;
  return result;
}

}  // namespace

std::string_view sequenceName(QuasiRandomSequence s) {
  return s == QuasiRandomSequence::Sobol ? "sobol" : "halton";
}

std::optional<QuasiRandomSequence> parseSequence(std::string_view text) {
  if (text == "sobol") return QuasiRandomSequence::Sobol;
  if (text == "halton") return QuasiRandomSequence::Halton;
  return std::nullopt;
}

Eigen::MatrixXd quasiRandomPoints(QuasiRandomSequence sequence, long count, int dimensions) {
  assert(dimensions >= 1 && dimensions <= kMaxQuasiRandomDimensions);
  Eigen::MatrixXd out(count, dimensions);
  if (sequence == QuasiRandomSequence::Halton) {
    for (long i = 0; i < count; ++i)
      for (int d = 0; d < dimensions; ++d)
        out(i, d) = radicalInverse(i + 1, kPrimes[static_cast<size_t>(d)]);
    return out;
  }
  // Antonov–Saleev: point i+1 = point i XOR the direction of the lowest zero bit of i.
  std::vector<std::array<uint32_t, kBits>> v;
  for (int d = 0; d < dimensions; ++d) v.push_back(directions(d));
  std::vector<uint32_t> x(static_cast<size_t>(dimensions), 0u);
  for (long i = 0; i < count; ++i) {
    for (int d = 0; d < dimensions; ++d) out(i, d) = x[static_cast<size_t>(d)] * 0x1p-32;
    const int c = std::countr_one(static_cast<unsigned long>(i));
    if (c >= kBits) break;
    for (int d = 0; d < dimensions; ++d)
      x[static_cast<size_t>(d)] ^= v[static_cast<size_t>(d)][static_cast<size_t>(c)];
  }
  return out;
}

}  // namespace exofit::workspace
