// SPDX-License-Identifier: GPL-3.0-or-later
// A small catalogue of deep-groove ball bearings (ISO 15 / miniature series) for the joints, and
// the bores that seat them: the outer ring pressed into the housing, a pin pressed through the
// inner ring.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "exofit/core/error.h"

namespace exofit::cadgen {

// One bearing: bore (inner ring) × outer diameter × width, mm.
struct Bearing {
  std::string_view name = {};  // "608", "688", "625", "MR128", …
  double boreMm = 0.0;
  double outerDiameterMm = 0.0;
  double widthMm = 0.0;
};

// The catalogue, largest outer diameter first.
std::span<const Bearing> bearingCatalogue();

// The catalogue entry named `name` (case-insensitive). Error: InvalidArgument listing the names.
Result<Bearing> findBearing(std::string_view name);

// How bores are sized for printing.
struct BoreAllowances {
  double pressFitMm = 0.1;      // housing bore = outer diameter − this (interference on diameter)
  double pinPressFitMm = 0.05;  // pin hole = pin diameter − this
  double clearanceMm = 0.4;     // shaft clearance hole = bore + this (for the inner ring's pin)
  // Rounding of the mouths of a bearing seat and of a distal boss's pin hole, a lead-in for
  // pressing the bearing or pin home: small, so the cylindrical land holds it over nearly its
  // whole length.
  double seatLeadInMm = 0.5;
};

// Diameter of the housing bore that holds `bearing`'s outer ring, mm.
double seatDiameterMm(const Bearing& bearing, const BoreAllowances& a);
// Diameter of a hole a pin of the bearing's bore presses into, mm.
double pinHoleDiameterMm(const Bearing& bearing, const BoreAllowances& a);
// Diameter of a hole the pin passes freely through, mm.
double clearanceHoleDiameterMm(const Bearing& bearing, const BoreAllowances& a);

// The largest bearing (by outer diameter) with outerDiameter/2 + wall ≤ housingRadiusMm,
// bore/2 + wall ≤ pinEndRadiusMm and width ≤ maxWidthMm; nullopt when none fits.
std::optional<Bearing> largestFitting(double housingRadiusMm, double pinEndRadiusMm,
                                      double maxWidthMm, double wallMm);

}  // namespace exofit::cadgen
