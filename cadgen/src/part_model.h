// SPDX-License-Identifier: GPL-3.0-or-later
// A part as cadgen composes it before meshing: skin-offset layer pieces over regions drawn on
// the skin, analytic solids (bosses, rings) joined with a fillet, and cuts (bores, slots); and
// the step that meshes, gates and fit-checks it.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <string_view>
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
using SkinSolidFunction = std::function<double(const Vec& pointMm, double skinDistanceMm)>;

// What a term of a part computes, written out: its kind and every value its function captures
// (numbers exactly, as hexadecimal floats; strings with their length). Two terms of one kind
// with the same recipe give the same values everywhere, so a part whose whole recipe (every
// term's, its box, its records and the options that realise it: partRecipe) is that of a part
// built before on the same skin comes out byte for byte the same, and need not be built again.
// Whoever makes a term's function writes its recipe from the same values, beside it.
class Recipe {
 public:
  explicit Recipe(std::string_view kind);
  Recipe& operator()(double value);
  Recipe& operator()(const Vec& value);
  Recipe& operator()(std::string_view text);
  Recipe& operator()(const std::vector<Vec>& points);
  template <class... T>
  Recipe& add(const T&... values) {
    ((*this)(values), ...);
    return *this;
  }
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

// A term's function and its recipe.
template <class F>
struct Keyed {
  F fn;
  std::string recipe;
};
using KeyedDistance = Keyed<DistanceFunction>;
using KeyedLayer = Keyed<LayerFunction>;
using KeyedSkinSolid = Keyed<SkinSolidFunction>;

// A cut (bore, slot) and the rounding of the edges it leaves: the part's border radius, or a
// small lead-in where a precision fit needs its full length (a bearing seat's land).
struct Cut {
  KeyedDistance distance;
  double roundingMm = -1.0;  // < 0: the part's border radius
};

struct PartModel {
  std::string name = {};
  std::string role = {};
  std::vector<KeyedLayer> layers = {};
  std::vector<KeyedDistance> solids = {};  // united with a fillet
  // Solids that also depend on the point's skin distance (bosses whose underside follows the
  // layer's inner surface), united with the same fillet.
  std::vector<KeyedSkinSolid> skinSolids = {};
  std::vector<Cut> cuts = {};  // subtracted last
  std::vector<BoreRecord> bores = {};
  std::vector<std::string> notes = {};
  Eigen::AlignedBox3d boundsMm = {};
  bool skinFitted = false;  // run the fit check on the inner surface
  double filletMm = 2.0;
};

// Everything realisePart makes `model` from, but the skin: the model's terms' recipes, its box,
// records and flags, and the options realisePart reads.
std::string partRecipe(const PartModel& model, const CadgenOptions& options, double voxelMm,
                       double minWallMm);

// Meshes, gates (wall = options.thicknessMm, or `minWallMm` when > 0) and, for skin-fitted
// parts, fit-checks `model`. With a `memo` (and no gap map asked for), a part it keeps under
// the model's recipe is taken from it instead, and a part built is given to it.
// Errors: meshing errors, naming the part; the memo's when it cannot keep the part.
Result<GeneratedPart> realisePart(const PartModel& model, const SkinSurface& skin,
                                  const CadgenOptions& options, double voxelMm,
                                  double minWallMm = 0.0, PartMemo* memo = nullptr);

}  // namespace exofit::cadgen::detail
