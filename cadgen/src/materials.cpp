// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/materials.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <string>

namespace exofit::cadgen {

namespace {

// Bulk densities of printed parts (g/cm³), from the materials' data sheets: polymer parts
// printed dense; metals as laser powder-bed fused.
const std::array<Material, 9> kMaterials{{{"pa12", 1.01},
                                          {"pla", 1.24},
                                          {"petg", 1.27},
                                          {"abs", 1.04},
                                          {"pa11", 1.03},
                                          {"tpu", 1.21},
                                          {"316l", 7.98},
                                          {"ti64", 4.43},
                                          {"alsi10mg", 2.67}}};

}  // namespace

std::span<const Material> materialCatalogue() { return kMaterials; }

Result<Material> findMaterial(std::string_view name) {
  std::string lower(name);
  std::ranges::transform(lower, lower.begin(),
                         [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const Material& m : kMaterials)
    if (m.name == lower) return m;
  std::string names;
  for (const Material& m : kMaterials) names += (names.empty() ? "" : ", ") + m.name;
  return fail(ErrorCode::InvalidArgument,
              fmt::format("unknown material '{}'; known: {}", name, names));
}

}  // namespace exofit::cadgen
