// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/units.h"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <string>

namespace exofit {

double millimetresPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Millimetre:
      return 1.0;
    case LengthUnit::Centimetre:
      return 10.0;
    case LengthUnit::Decimetre:
      return 100.0;
    case LengthUnit::Metre:
      return 1000.0;
  }
  return 1.0;
}

std::string_view unitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Millimetre:
      return "mm";
    case LengthUnit::Centimetre:
      return "cm";
    case LengthUnit::Decimetre:
      return "dm";
    case LengthUnit::Metre:
      return "m";
  }
  return "mm";
}

std::optional<LengthUnit> parseUnit(std::string_view text) {
  std::string lower;
  for (char c : text)
    lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  for (LengthUnit u :
       {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Decimetre, LengthUnit::Metre})
    if (lower == unitName(u)) return u;
  return std::nullopt;
}

Result<UnitInference> inferUnits(const Vertices& points) {
  if (points.rows() == 0) return fail(ErrorCode::TooFewElements, "no points to infer units from");
  if (!points.allFinite())
    return fail(ErrorCode::NonFiniteValue, "coordinates contain NaN or infinity");
  const Eigen::AlignedBox3d box = boundingBox(points);
  const double extent = box.sizes().maxCoeff();
  // Candidates in order of how often scanners write them; the ranges are disjoint anyway.
  constexpr std::array order{LengthUnit::Millimetre, LengthUnit::Metre, LengthUnit::Centimetre,
                             LengthUnit::Decimetre};
  for (LengthUnit u : order) {
    const double mm = extent * millimetresPer(u);
    if (mm >= kBodyExtentMinMm && mm <= kBodyExtentMaxMm)
      return UnitInference{.unit = u, .largestExtentInFileUnits = extent, .inferred = true};
  }
  return fail(ErrorCode::UnitsUndetermined,
              fmt::format("largest extent {:.6g} file units fits no human body in mm, cm, dm or m "
                          "({:.0f}-{:.0f} mm); pass --units mm|cm|dm|m if the scan is correct",
                          extent, kBodyExtentMinMm, kBodyExtentMaxMm));
}

void scaleToMillimetres(Vertices& points, LengthUnit unit) { points *= millimetresPer(unit); }

}  // namespace exofit
