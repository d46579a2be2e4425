// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/bearing_catalogue.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>

namespace exofit::cadgen {

namespace {

// Dimensions from the ISO 15 / miniature series (shielded ZZ widths where they differ).
constexpr std::array kBearings{
    Bearing{"608", 8.0, 22.0, 7.0}, Bearing{"688", 8.0, 16.0, 5.0},
    Bearing{"625", 5.0, 16.0, 5.0}, Bearing{"MR128", 8.0, 12.0, 3.5},
    Bearing{"623", 3.0, 10.0, 4.0}, Bearing{"MR105", 5.0, 10.0, 4.0},
    Bearing{"MR85", 5.0, 8.0, 2.5}, Bearing{"MR63", 3.0, 6.0, 2.5},
};

bool equalNoCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::span<const Bearing> bearingCatalogue() { return kBearings; }

Result<Bearing> findBearing(std::string_view name) {
  for (const Bearing& b : kBearings)
    if (equalNoCase(b.name, name)) return b;
  std::string names;
  for (const Bearing& b : kBearings) names += (names.empty() ? "" : ", ") + std::string(b.name);
  return fail(ErrorCode::InvalidArgument,
              fmt::format("unknown bearing '{}'; the catalogue has {}", name, names));
}

double seatDiameterMm(const Bearing& b, const BoreAllowances& a) {
  return b.outerDiameterMm - a.pressFitMm;
}
double pinHoleDiameterMm(const Bearing& b, const BoreAllowances& a) {
  return b.boreMm - a.pinPressFitMm;
}
double clearanceHoleDiameterMm(const Bearing& b, const BoreAllowances& a) {
  return b.boreMm + a.clearanceMm;
}

std::optional<Bearing> largestFitting(double housingRadiusMm, double pinEndRadiusMm,
                                      double maxWidthMm, double wallMm) {
  for (const Bearing& b : kBearings)
    if (0.5 * b.outerDiameterMm + wallMm <= housingRadiusMm &&
        0.5 * b.boreMm + wallMm <= pinEndRadiusMm && b.widthMm <= maxWidthMm)
      return b;
  return std::nullopt;
}

}  // namespace exofit::cadgen
