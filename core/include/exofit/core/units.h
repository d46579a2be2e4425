// SPDX-License-Identifier: GPL-3.0-or-later
// Length units. Inside exofit every length is in millimetres; a file's unit is found (or given)
// once, at the door, and the geometry is scaled to mm there.
#pragma once

#include <optional>
#include <string_view>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit {

enum class LengthUnit { Millimetre, Centimetre, Decimetre, Metre };

// Millimetres per unit (1, 10, 100, 1000).
double millimetresPer(LengthUnit unit);

// Short name as used on the command line and in files: "mm", "cm", "dm", "m".
std::string_view unitName(LengthUnit unit);

// Parses "mm", "cm", "dm" or "m" (case-insensitive); nullopt otherwise.
std::optional<LengthUnit> parseUnit(std::string_view text);

// The plausible size of a scanned human upper body (torso + one arm) up to a whole body:
// the largest bounding-box extent, in mm, must lie in this range. The range is narrower than a
// factor of 10, so at most one of mm/cm/dm/m fits any extent.
inline constexpr double kBodyExtentMinMm = 300.0;
inline constexpr double kBodyExtentMaxMm = 2600.0;

// How the unit was decided.
struct UnitInference {
  LengthUnit unit = LengthUnit::Millimetre;
  double largestExtentInFileUnits = 0.0;  // largest bounding-box side, in the file's own units
  bool inferred = true;                   // false when the caller forced the unit
};

// Picks the unit that makes the largest bounding-box extent of `points` body-sized.
// Errors: TooFewElements (no points), NonFiniteValue, UnitsUndetermined (no unit fits; the
// message gives the extent and suggests --units).
Result<UnitInference> inferUnits(const Vertices& points);

// `points` scaled from `unit` to millimetres, in place.
void scaleToMillimetres(Vertices& points, LengthUnit unit);

}  // namespace exofit
