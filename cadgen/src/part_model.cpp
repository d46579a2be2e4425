// SPDX-License-Identifier: GPL-3.0-or-later
#include "part_model.h"

#include <fmt/format.h>

#include <limits>

#include "exofit/cadgen/fit_check.h"
#include "exofit/cadgen/implicit_mesher.h"
#include "exofit/cadgen/offset_shell.h"
#include "exofit/cadgen/part_gate.h"

namespace exofit::cadgen::detail {

namespace {

// The values of a part's terms at a point: the union of its layer pieces (and the inner surface
// of the piece whose region holds the point's footprint), each solid, each cut.
struct PartTerms {
  double layer = std::numeric_limits<double>::infinity();
  double innerMm = 0.0;
  std::vector<double> solidValues;
  std::vector<double> cutValues;
};

// The union of the layer pieces at `p`; also the skin distance there and the inner surface of
// the piece whose region holds the point's footprint.
double layerValue(const Vec& p, const SkinDistanceField* field,
                  const std::vector<LayerFunction>& layers, double w, double r, double& d,
                  double& innerMm) {
  double value = std::numeric_limits<double>::infinity();
  d = 0.0;
  if (!field) return value;
  d = field->signedDistanceMm(p);
  const Vec foot = field->smoothFootprintMm(p, d);
  double best = std::numeric_limits<double>::infinity();
  for (const LayerFunction& layer : layers) {
    const LayerSample s = layer(foot, p);
    value = std::min(value, slopedShellValue(d, s.region, s.innerMm, s.slope, w, r));
    if (s.region < best) best = s.region, innerMm = s.innerMm;
  }
  return value;
}

PartTerms evaluateTerms(const Vec& p, const SkinDistanceField* field,
                        const std::vector<LayerFunction>& layers,
                        const std::vector<DistanceFunction>& solids,
                        const std::vector<std::function<double(const Vec&, double)>>& skinSolids,
                        const std::vector<DistanceFunction>& cuts, double w, double r) {
  PartTerms t;
  double d = 0.0;
  t.layer = layerValue(p, field, layers, w, r, d, t.innerMm);
  t.solidValues.reserve(solids.size() + skinSolids.size());
  for (const DistanceFunction& s : solids) t.solidValues.push_back(s(p));
  for (const auto& s : skinSolids) t.solidValues.push_back(s(p, d));
  t.cutValues.reserve(cuts.size());
  for (const DistanceFunction& c : cuts) t.cutValues.push_back(c(p));
  return t;
}

}  // namespace

Result<GeneratedPart> realisePart(const PartModel& model, const SkinSurface& skin,
                                  const CadgenOptions& options, double voxelMm, double minWallMm) {
  const OffsetShellOptions shell{.clearanceMm = options.clearanceMm,
                                 .thicknessMm = options.thicknessMm,
                                 .meshing = {.voxelMm = voxelMm}};
  const double w = modelledThicknessMm(shell);
  const double r = borderRadiusMm(shell);
  const auto layers = model.layers;
  const auto solids = model.solids;
  const auto skinSolids = model.skinSolids;
  const auto cuts = model.cuts;
  const double fillet = model.filletMm;
  // A part's box is an estimate by its builder; the mesher closes the solid at the box, so a
  // solid that reaches the box would come out clipped, with flat faces and thin walls. A mesh
  // that reaches the box is therefore meshed again in a larger one.
  Eigen::AlignedBox3d bounds = model.boundsMm;
  std::shared_ptr<SkinDistanceField> field;
  Result<Mesh> mesh = fail(ErrorCode::InvalidArgument, "not meshed");
  const bool needsField = !model.layers.empty() || !model.skinSolids.empty();
  for (int attempt = 0;; ++attempt) {
    if (needsField)
      field = std::make_shared<SkinDistanceField>(skin, samplingBox(bounds, voxelMm));
    const ImplicitSolid solid{.signedDistanceMm =
                                  [=](const Vec& p) {
                                    double d = 0.0, inner = 0.0;
                                    double f = layerValue(p, field.get(), layers, w, r, d, inner);
                                    for (const DistanceFunction& s : solids)
                                      f = uniteRound(f, s(p), fillet);
                                    for (const auto& s : skinSolids)
                                      f = uniteRound(f, s(p, d), fillet);
                                    // Cut edges are rounded like the rims: a hole or slot that
                                    // leaves a surface obliquely would otherwise leave a knife edge
                                    // (a wall thinner than w) on one side.
                                    for (const DistanceFunction& c : cuts)
                                      f = subtractRound(f, c(p), r);
                                    return f;
                                  },
                              .boundsMm = bounds,
                              .lipschitz = 1.5};
    mesh = meshImplicit(solid, {.voxelMm = voxelMm});
    if (!mesh) return std::unexpected(withContext(mesh.error(), model.name));
    const Eigen::AlignedBox3d reached = boundingBox(mesh->vertices);
    Eigen::AlignedBox3d inner = bounds;
    inner.min().array() += voxelMm;
    inner.max().array() -= voxelMm;
    if (inner.contains(reached) || attempt == 3) break;
    const Eigen::Vector3d grow = (0.25 * bounds.sizes()).cwiseMax(10.0);
    for (int k = 0; k < 3; ++k) {
      if (reached.min()[k] < inner.min()[k]) bounds.min()[k] -= grow[k];
      if (reached.max()[k] > inner.max()[k]) bounds.max()[k] += grow[k];
    }
  }

  GeneratedPart part;
  part.mesh = std::move(*mesh);
  PartRecord& rec = part.record;
  rec.name = model.name;
  rec.role = model.role;
  rec.bores = model.bores;
  rec.notes = model.notes;
  rec.gate = gatePart(part.mesh, {.minWallMm = minWallMm > 0.0 ? minWallMm : options.thicknessMm,
                                  .printerResolutionMm = options.printerResolutionMm});
  const double volume = rec.gate.volumeMm3.value_or(signedVolume(part.mesh));
  rec.volumeCm3 = volume / 1000.0;
  rec.massG = rec.volumeCm3 * options.material.densityGPerCm3;
  if (model.skinFitted && field) {
    // The intended gap at a face is the inner surface of the layer piece its footprint lies in;
    // a face that a solid (boss, ring) or a cut (bore, slot) makes is not skin-fitted surface
    // (the inner ring's bore faces the arm but is sized by t, not by g).
    const GapTarget target = [=](const Vec& p) {
      const PartTerms t = evaluateTerms(p, field.get(), layers, solids, skinSolids, cuts, w, r);
      double solid = std::numeric_limits<double>::infinity();
      for (double s : t.solidValues) solid = std::min(solid, s);
      double cut = -std::numeric_limits<double>::infinity();
      for (double c : t.cutValues) cut = std::max(cut, -c);
      // The blends to bosses and rings (fillet radius) and the rounded rims of cuts, plus a
      // voxel, are joint hardware, not shell: the fit is measured away from them.
      if (!(t.layer <= solid && t.layer >= cut) || solid < fillet + voxelMm || -cut < r + voxelMm)
        return std::numeric_limits<double>::quiet_NaN();
      return t.innerMm;
    };
    rec.fit = measureFit(part.mesh, skin, target, w);
    if (options.gapMaps) part.gapMap = gapMap(part.mesh, skin, target, w);
  }
  return part;
}

}  // namespace exofit::cadgen::detail
