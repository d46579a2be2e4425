// SPDX-License-Identifier: GPL-3.0-or-later
// A part as cadgen composes it before meshing: skin-offset layer pieces over regions drawn on
// the skin, analytic solids (bosses, rings) joined with a fillet, and cuts (bores, slots); and
// the step that meshes, gates and fit-checks it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/sdf_primitives.h"
#include "exofit/cadgen/skin_surface.h"

namespace exofit::cadgen::detail {

using Vec = Eigen::Vector3d;

// A layer piece evaluated at a footprint on the skin (and at the point itself, for coordinates
// that must not jump where neighbouring points have distant footprints): region value (< 0
// inside) and the skin distance of the piece's inner surface there.
struct LayerSample {
  double region = 1.0;
  double innerMm = 0.0;
  double slope = 0.0;  // |d innerMm / d arc length along the skin| (ramps between layers)
};
using LayerFunction = std::function<LayerSample(const Vec& footprintMm, const Vec& pointMm)>;

// A cut (bore, slot) and the rounding of the edges it leaves: the part's border radius, or a
// small lead-in where a precision fit needs its full length (a bearing seat's land).
struct Cut {
  DistanceFunction distance;
  double roundingMm = -1.0;  // < 0: the part's border radius
};

struct PartModel {
  std::string name = {};
  std::string role = {};
  std::vector<LayerFunction> layers = {};
  std::vector<DistanceFunction> solids = {};  // united with a fillet
  // Solids that also depend on the point's skin distance (bosses whose underside follows the
  // layer's inner surface), united with the same fillet.
  std::vector<std::function<double(const Vec& pointMm, double skinDistanceMm)>> skinSolids = {};
  std::vector<Cut> cuts = {};  // subtracted last
  std::vector<BoreRecord> bores = {};
  std::vector<std::string> notes = {};
  Eigen::AlignedBox3d boundsMm = {};
  bool skinFitted = false;  // run the fit check on the inner surface
  double filletMm = 2.0;
};

// Meshes, gates (wall = options.thicknessMm, or `minWallMm` when > 0) and, for skin-fitted
// parts, fit-checks `model`. Errors: meshing errors, naming the part.
Result<GeneratedPart> realisePart(const PartModel& model, const SkinSurface& skin,
                                  const CadgenOptions& options, double voxelMm,
                                  double minWallMm = 0.0);

}  // namespace exofit::cadgen::detail
