// SPDX-License-Identifier: GPL-3.0-or-later
#include "part_model.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>
#include <vector>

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
                        const std::vector<SkinSolidFunction>& skinSolids,
                        const std::vector<Cut>& cuts, double w, double r) {
  PartTerms t;
  double d = 0.0;
  t.layer = layerValue(p, field, layers, w, r, d, t.innerMm);
  t.solidValues.reserve(solids.size() + skinSolids.size());
  for (const DistanceFunction& s : solids) t.solidValues.push_back(s(p));
  for (const auto& s : skinSolids) t.solidValues.push_back(s(p, d));
  t.cutValues.reserve(cuts.size());
  for (const Cut& c : cuts) t.cutValues.push_back(c.distance.fn(p));
  return t;
}

// Moves each vertex that lies on a cut's own surface (a bore's wall or floor, a slot's side)
// onto that surface exactly: the mesher places it within a fraction of a voxel, which tilts a
// 5 mm bearing seat by tenths of a degree (up to 0.77° at 1 mm on the synthetic subject,
// against the 0.2° a precision fit needs). A vertex qualifies when one cut is within half a
// voxel of it, every other cut is at least the larger of the two cuts' roundings away, and the
// uncut part lies at least the cut's rounding deep, so the part's value there is exactly that
// cut's (subtractRound is exact there); a cut is an exact signed distance (cylinders, boxes),
// so one step along its gradient lands on it. The rounded mouth of a bore is left as meshed.
void snapToCuts(Mesh& mesh, const std::function<double(const Vec&)>& uncut,
                const std::vector<Cut>& cuts, const std::vector<double>& rounding, double voxelMm) {
  if (cuts.empty()) return;
  const Eigen::Index nv = mesh.vertexCount();
  std::vector<Vec> target(static_cast<std::size_t>(nv));  // where each vertex would snap to
  std::vector<char> moves(static_cast<std::size_t>(nv), 0);
  tbb::parallel_for(Eigen::Index(0), nv, [&](Eigen::Index v) {
    const Vec p = mesh.vertices.row(v).transpose();
    std::vector<double> values(cuts.size());
    std::size_t nearest = 0;
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      values[k] = cuts[k].distance.fn(p);
      if (std::abs(values[k]) < std::abs(values[nearest])) nearest = k;
    }
    const double nearestValue = values[nearest], rn = rounding[nearest];
    if (std::abs(nearestValue) > 0.5 * voxelMm) return;
    for (std::size_t k = 0; k < cuts.size(); ++k)
      if (k != nearest && std::abs(values[k]) < std::max(rn, rounding[k])) return;
    const DistanceFunction& cut = cuts[nearest].distance.fn;
    constexpr double h = 1e-4;
    Vec gradient;
    for (int k = 0; k < 3; ++k)
      gradient[k] = (cut(p + h * Vec::Unit(k)) - cut(p - h * Vec::Unit(k))) / (2.0 * h);
    if (!(gradient.norm() > 0.5)) return;  // an edge or corner of the cut: leave it
    const Vec q = p - nearestValue * gradient.normalized();
    if (std::abs(cut(q)) > 1e-6 || uncut(q) > -rn) return;
    target[static_cast<std::size_t>(v)] = q;
    moves[static_cast<std::size_t>(v)] = 1;
  });
  // A snap is kept only if it folds none of the vertex's faces, whichever of the face's other
  // vertices snap too: no face turns by more than 30° or shrinks below a quarter of its area.
  std::vector<std::vector<Eigen::Index>> facesAt(static_cast<std::size_t>(nv));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(mesh.faces(f, k));
      if (moves[v]) facesAt[v].push_back(f);
    }
  const double cos30 = std::cos(30.0 * std::numbers::pi / 180.0);
  std::vector<char> refused(static_cast<std::size_t>(nv), 0);
  tbb::parallel_for(Eigen::Index(0), nv, [&](Eigen::Index v) {
    if (!moves[static_cast<std::size_t>(v)]) return;
    auto at = [&](Eigen::Index w) { return Vec(mesh.vertices.row(w).transpose()); };
    for (Eigen::Index f : facesAt[static_cast<std::size_t>(v)]) {
      const std::array<Eigen::Index, 3> idx{mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)};
      const Vec before = (at(idx[1]) - at(idx[0])).cross(at(idx[2]) - at(idx[0]));
      for (int combo = 0; combo < 8; ++combo) {
        std::array<Vec, 3> q;
        bool possible = true;
        for (int k = 0; k < 3; ++k) {
          const bool moved = (combo >> k) & 1;
          if (idx[k] == v && !moved) possible = false;  // v snaps in every state considered
          if (moved && !moves[static_cast<std::size_t>(idx[k])]) possible = false;
          q[k] = moved ? target[static_cast<std::size_t>(idx[k])] : at(idx[k]);
        }
        if (!possible) continue;
        const Vec after = (q[1] - q[0]).cross(q[2] - q[0]);
        if (after.norm() < 0.25 * before.norm() ||
            after.dot(before) < cos30 * after.norm() * before.norm()) {
          refused[static_cast<std::size_t>(v)] = 1;
          return;
        }
      }
    }
  });
  for (Eigen::Index v = 0; v < nv; ++v)
    if (moves[static_cast<std::size_t>(v)] && !refused[static_cast<std::size_t>(v)])
      mesh.vertices.row(v) = target[static_cast<std::size_t>(v)].transpose();
}

}  // namespace

Recipe::Recipe(std::string_view kind) : text_(kind) {}

Recipe& Recipe::operator()(double value) {
  fmt::format_to(std::back_inserter(text_), " {:a}", value);
  return *this;
}

Recipe& Recipe::operator()(const Vec& value) { return (*this)(value.x())(value.y())(value.z()); }

Recipe& Recipe::operator()(std::string_view text) {
  fmt::format_to(std::back_inserter(text_), " {}:{}", text.size(), text);
  return *this;
}

Recipe& Recipe::operator()(const std::vector<Vec>& points) {
  fmt::format_to(std::back_inserter(text_), " [{}", points.size());
  for (const Vec& p : points) (*this)(p);
  text_ += "]";
  return *this;
}

// A field added to a part model or a bore must be added to the recipe below: the sizes (x86-64,
// libstdc++) tell.
static_assert(sizeof(BoreRecord) == 160, "BoreRecord changed: put the new field in partRecipe");
static_assert(sizeof(PartModel) == 272, "PartModel changed: put the new field in partRecipe");

std::string partRecipe(const PartModel& m, const CadgenOptions& o, double voxelMm,
                       double minWallMm) {
  Recipe r("part 1");
  r.add(m.name, m.role, m.skinFitted ? 1.0 : 0.0, m.filletMm);
  if (m.boundsMm.isEmpty())
    r("no box");
  else
    r.add(m.boundsMm.min(), m.boundsMm.max());
  r.add(o.clearanceMm, o.thicknessMm, o.printerResolutionMm, voxelMm, minWallMm);
  r.add(o.material.name, o.material.densityGPerCm3);
  r("notes")(double(m.notes.size()));
  for (const std::string& note : m.notes) r(note);
  r("bores")(double(m.bores.size()));
  for (const BoreRecord& b : m.bores)
    r.add(b.joint, b.kind, b.bearing, b.diameterMm, b.depthMm, b.axis.pointMm, b.axis.direction);
  r("layers")(double(m.layers.size()));
  for (const KeyedLayer& t : m.layers) r(t.recipe);
  r("solids")(double(m.solids.size()));
  for (const KeyedDistance& t : m.solids) r(t.recipe);
  r("skin solids")(double(m.skinSolids.size()));
  for (const KeyedSkinSolid& t : m.skinSolids) r(t.recipe);
  r("cuts")(double(m.cuts.size()));
  for (const Cut& c : m.cuts) r.add(c.distance.recipe, c.roundingMm);
  return r.str();
}

namespace {

// The part's record and mesh from what realising it made and measured.
GeneratedPart assemble(const PartModel& model, KeptPart kept, std::optional<Mesh> gaps,
                       const CadgenOptions& options) {
  GeneratedPart part;
  part.mesh = std::move(kept.mesh);
  part.gapMap = std::move(gaps);
  PartRecord& rec = part.record;
  rec.name = model.name;
  rec.role = model.role;
  rec.bores = model.bores;
  rec.notes = model.notes;
  rec.gate = std::move(kept.gate);
  const double volume = rec.gate.volumeMm3.value_or(signedVolume(part.mesh));
  rec.volumeCm3 = volume / 1000.0;
  rec.massG = rec.volumeCm3 * options.material.densityGPerCm3;
  rec.fit = std::move(kept.fit);
  return part;
}

}  // namespace

Result<GeneratedPart> realisePart(const PartModel& model, const SkinSurface& skin,
                                  const CadgenOptions& options, double voxelMm, double minWallMm,
                                  PartMemo* memo) {
  const bool memoised = memo != nullptr && !options.gapMaps;
  std::string recipe;
  if (memoised) {
    recipe = partRecipe(model, options, voxelMm, minWallMm);
    if (std::optional<KeptPart> kept = memo->find(model.name, recipe))
      return assemble(model, std::move(*kept), std::nullopt, options);
  }
  const OffsetShellOptions shell{.clearanceMm = options.clearanceMm,
                                 .thicknessMm = options.thicknessMm,
                                 .meshing = {.voxelMm = voxelMm}};
  const double w = modelledThicknessMm(shell);
  const double r = borderRadiusMm(shell);
  std::vector<LayerFunction> layers;
  for (const KeyedLayer& l : model.layers) layers.push_back(l.fn);
  std::vector<DistanceFunction> solids;
  for (const KeyedDistance& s : model.solids) solids.push_back(s.fn);
  std::vector<SkinSolidFunction> skinSolids;
  for (const KeyedSkinSolid& s : model.skinSolids) skinSolids.push_back(s.fn);
  const auto cuts = model.cuts;
  std::vector<double> rounding;  // of each cut's edges
  for (const Cut& c : cuts) rounding.push_back(c.roundingMm >= 0.0 ? c.roundingMm : r);
  const double fillet = model.filletMm;
  // A part's box is an estimate by its builder; the mesher closes the solid at the box, so a
  // solid that reaches the box would come out clipped, with flat faces and thin walls. A mesh
  // that reaches the box is therefore meshed again in a larger one.
  Eigen::AlignedBox3d bounds = model.boundsMm;
  std::shared_ptr<SkinDistanceField> field;
  std::function<double(const Vec&)> uncut;  // the part before its cuts
  Result<Mesh> mesh = fail(ErrorCode::InvalidArgument, "not meshed");
  const bool needsField = !model.layers.empty() || !model.skinSolids.empty();
  for (int attempt = 0;; ++attempt) {
    if (needsField)
      field = std::make_shared<SkinDistanceField>(skin, samplingBox(bounds, voxelMm));
    uncut = [=](const Vec& p) {
      double d = 0.0, inner = 0.0;
      double f = layerValue(p, field.get(), layers, w, r, d, inner);
      for (const DistanceFunction& s : solids) f = uniteRound(f, s(p), fillet);
      for (const auto& s : skinSolids) f = uniteRound(f, s(p, d), fillet);
      return f;
    };
    const ImplicitSolid solid{.signedDistanceMm =
                                  [=](const Vec& p) {
                                    double f = uncut(p);
                                    // Cut edges are rounded like the rims: a hole or slot that
                                    // leaves a surface obliquely would otherwise leave a knife edge
                                    // (a wall thinner than w) on one side. A bearing seat's mouth
                                    // gets its own small lead-in.
                                    for (std::size_t k = 0; k < cuts.size(); ++k)
                                      f = subtractRound(f, cuts[k].distance.fn(p), rounding[k]);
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

  KeptPart kept;
  kept.mesh = std::move(*mesh);
  snapToCuts(kept.mesh, uncut, cuts, rounding, voxelMm);
  kept.gate = gatePart(kept.mesh, {.minWallMm = minWallMm > 0.0 ? minWallMm : options.thicknessMm,
                                   .printerResolutionMm = options.printerResolutionMm});
  std::optional<Mesh> gaps;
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
    kept.fit = measureFit(kept.mesh, skin, target, w, {}, field.get());
    if (options.gapMaps) gaps = gapMap(kept.mesh, skin, target, w, {}, field.get());
  }
  if (memoised)
    if (Status s = memo->keep(model.name, recipe, kept); !s)
      return std::unexpected(withContext(s.error(), model.name));
  return assemble(model, std::move(kept), std::move(gaps), options);
}

}  // namespace exofit::cadgen::detail
