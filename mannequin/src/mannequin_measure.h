// SPDX-License-Identifier: GPL-3.0-or-later
// Measuring an implicit surface: where rays leave it, girths of cross-sections, caliper
// extents and the coronal silhouette. All in the model frame, mm.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "mannequin_sdf.h"

namespace exofit::mannequin::detail {

using Field = std::function<double(const Vec3&)>;

// The body's field restricted to the nodes that can matter within `radiusMm` of `centre`: exact
// where |f| < bandMm, clamped to ±bandMm elsewhere (still safe for sphere stepping); the full
// field outside that sphere.
class LocalField {
 public:
  LocalField(const ImplicitBody& body, const Vec3& centre, double radiusMm, double bandMm);
  double operator()(const Vec3& p) const;
  Field field() const {
    return [this](const Vec3& p) { return (*this)(p); };
  }

 private:
  const ImplicitBody* body_;
  Vec3 centre_;
  double radius_, band_;
  std::vector<int> nodes_;
};

// Distance along the unit `direction` from `origin` (inside, f < 0) to where the surface is
// first crossed outward, to 1e-6 mm; nullopt when `origin` is outside or nothing is crossed
// within `maxMm`.
std::optional<double> exitDistance(const Field& f, const Vec3& origin, const Vec3& direction,
                                   double maxMm = 2000.0);

// The cross-section of the surface in the plane through `centre` (inside) normal to `normal`,
// traced by `rays` rays from the centre (star-shaped sections).
struct Section {
  double perimeterMm = 0.0;      // polygon through the exits
  double maxRadiusMm = 0.0;      // largest centre → exit distance
  Vec3 centroid = Vec3::Zero();  // area centroid of the polygon
  bool complete = false;         // every ray found an exit
};
Section traceSection(const Field& f, const Vec3& centre, const Vec3& normal, int rays = 720);

// The smallest value of f on the line {(x, y, z): y ∈ [yMin, yMax]} and where it is; the march
// stops early once a value below `stopBelow` is seen.
struct LineMinimum {
  double value;
  double y;
};
LineMinimum minimumAlongY(const Field& f, double x, double z, double yMin, double yMax,
                          double stopBelow);

// Whether the line {(x, y, z): y ∈ [yMin, yMax]} meets the inside (the coronal silhouette).
bool silhouetteCovers(const Field& f, double x, double z, double yMin, double yMax);

// The y in [yMin, yMax] where f is smallest along that line (the touching point).
double closestAlongY(const Field& f, double x, double z, double yMin, double yMax);

}  // namespace exofit::mannequin::detail
