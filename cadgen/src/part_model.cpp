// SPDX-License-Identifier: GPL-3.0-or-later
#include "part_model.h"

#include <fmt/format.h>

#include <limits>

#include "exofit/cadgen/fit_check.h"
#include "exofit/cadgen/implicit_mesher.h"
#include "exofit/cadgen/offset_shell.h"
#include "exofit/cadgen/part_gate.h"

namespace exofit::cadgen::detail {

Result<GeneratedPart> realisePart(const PartModel& model, const SkinSurface& skin,
                                  const CadgenOptions& options, double voxelMm, double minWallMm) {
  const OffsetShellOptions shell{.clearanceMm = options.clearanceMm,
                                 .thicknessMm = options.thicknessMm,
                                 .meshing = {.voxelMm = voxelMm}};
  const double w = modelledThicknessMm(shell);
  const double r = borderRadiusMm(shell);
  const auto layers = model.layers;
  const auto solids = model.solids;
  const auto cuts = model.cuts;
  const double fillet = model.filletMm;
  // A part's box is an estimate by its builder; the mesher closes the solid at the box, so a
  // solid that reaches the box would come out clipped, with flat faces and thin walls. A mesh
  // that reaches the box is therefore meshed again in a larger one.
  Eigen::AlignedBox3d bounds = model.boundsMm;
  std::shared_ptr<SkinDistanceField> field;
  Result<Mesh> mesh = fail(ErrorCode::InvalidArgument, "not meshed");
  for (int attempt = 0;; ++attempt) {
    if (!model.layers.empty()) field = std::make_shared<SkinDistanceField>(skin, bounds);
    const ImplicitSolid solid{.signedDistanceMm =
                                  [=](const Vec& p) {
                                    double f = std::numeric_limits<double>::infinity();
                                    if (field) {
                                      const auto [d, grad] = field->distanceAndGradient(p);
                                      const double len = grad.norm();
                                      const Vec foot = len > 1e-9 ? Vec(p - d * grad / len) : p;
                                      for (const LayerFunction& layer : layers) {
                                        const LayerSample s = layer(foot);
                                        f = std::min(f, shellValue(d, s.region, s.innerMm, w, r));
                                      }
                                    }
                                    for (const DistanceFunction& s : solids)
                                      f = uniteRound(f, s(p), fillet);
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
    // The intended gap at a face is the inner surface of the layer piece its footprint lies in.
    const GapTarget target = [field, layers](const Vec& p) {
      const Vec foot = field->footprintMm(p);
      double best = std::numeric_limits<double>::infinity(), inner = 0.0;
      for (const LayerFunction& layer : layers) {
        const LayerSample s = layer(foot);
        if (s.region < best) best = s.region, inner = s.innerMm;
      }
      return inner;
    };
    rec.fit = measureFit(part.mesh, skin, target, w);
    if (options.gapMaps) part.gapMap = gapMap(part.mesh, skin, target, w);
  }
  return part;
}

}  // namespace exofit::cadgen::detail
