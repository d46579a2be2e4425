// SPDX-License-Identifier: GPL-3.0-or-later
// The method of [PM18] §3 (spec §2), step by step, on a scan put in the working frame W (x
// lateral toward the scanned arm, y anterior, z superior, mm). Each step takes an override of
// its landmark instead of detecting it, so everything downstream follows the override.
#include "exofit/landmarks/detect_landmarks.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>

#include "arm_geometry.h"
#include "body_analysis.h"
#include "image_analysis.h"
#include "mesh_queries.h"

namespace exofit::landmarks {

namespace {

using namespace detail;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// P8 is at the distal end of the run of sections within this girth rise of the narrowest.
constexpr double kWristRunRise = 0.05;
// Below this girth rise past the wrist the scan holds no hand.
constexpr double kNoHandRise = 0.05;

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

Image2 toImage(const Grid2& g, const std::vector<float>& values) {
  return Image2{g.width, g.height, g.uMin, g.vMax, g.pixelMm, values};
}

Image2 maskImage(const Silhouette& s) {
  std::vector<float> v(s.mask.begin(), s.mask.end());
  return toImage(s.grid, v);
}

// Everything the steps share, in W.
struct Work {
  Mesh mesh;
  Vertices points;  // surface sample in W
  std::vector<Part> part;
  Eigen::Affine3d workFromScan = Eigen::Affine3d::Identity();
  Eigen::Affine3d scanFromWork = Eigen::Affine3d::Identity();
  ArmSkeleton arm;
  LimbAxis humerus, forearm;
  Vector3d elbowCoarse = Vector3d::Zero();
  Vector3d handTip = Vector3d::Zero();
  double trunkTop = 0.0;
  const LandmarkOptions* options = nullptr;
  const LandmarkOverrides* overrides = nullptr;
  LandmarkResult* result = nullptr;
  LandmarkDiagnostics* diagnostics = nullptr;

  std::optional<Vector3d> overrideOf(LandmarkId id) const {
    const auto it = overrides->positionsMm.find(id);
    if (it == overrides->positionsMm.end()) return std::nullopt;
    return workFromScan * it->second;
  }
  // Records a landmark found at pW (working frame).
  void put(LandmarkId id, const Vector3d& pW, LandmarkQuality q) {
    const bool overridden = overrides->positionsMm.contains(id);
    if (overridden) q = LandmarkQuality{1.0, "placed by hand", 0.0, ""};
    result->landmarks[id] = Landmark{
        .positionMm = scanFromWork * pW,
        .source = overridden ? LandmarkSource::Override : LandmarkSource::Detected,
        .confidence = q.confidence,
        .measure = q.unit.empty() ? fmt::format("{} {:.2f}", q.figure, q.value)
                                  : fmt::format("{} {:.1f} {}", q.figure, q.value, q.unit)};
    result->quality[id] = q;
  }
  Vector3d landmarkW(LandmarkId id) const {
    return workFromScan * result->landmarks.at(id).positionMm;
  }
  Axis axisToScan(const Vector3d& pW, const Vector3d& dW) const {
    return Axis{.pointMm = scanFromWork * pW,
                .direction = (scanFromWork.linear() * dW).normalized()};
  }
  bool isForearmOrHand(const Vector3d& c) const {
    const Vector3d d = forearm.direction;
    const Vector3d e = elbowCoarse;
    const double t = (c - e).dot(d);
    if (t < forearm.radiusMm + 15.0) return false;
    const double len = (handTip - e).dot(d) + 30.0;
    if (t > len) return false;
    const Vector3d off = (c - e) - t * d;
    return off.norm() < 1.6 * std::max(forearm.radiusMm, 30.0) + 15.0;
  }
};

// The arm's two axes from cross-sections, and where the hand ends.
void fitArmAxes(Work& w) {
  const ArmSkeleton& a = w.arm;
  w.humerus = fitLimbAxis(w.points, a.samples, a.root, a.elbow, 0.1, 0.75);
  double tipAlong = 0.0;
  for (const auto& c : a.centreline) tipAlong = std::max(tipAlong, (c - a.elbow).dot(a.foreDir));
  w.handTip = a.elbow + tipAlong * a.foreDir;
  w.forearm = fitLimbAxis(w.points, a.samples, a.elbow, w.handTip, 0.2, 0.5);
  w.elbowCoarse =
      closestApproach(w.humerus.point, w.humerus.direction, w.forearm.point, w.forearm.direction)
          .first;
  // Recompute the tip along the refined forearm.
  tipAlong = 0.0;
  for (int i : a.samples) {
    const Vector3d p = w.points.row(i).transpose();
    if ((p - w.elbowCoarse).dot(w.humerus.direction) < -40.0) continue;
    tipAlong = std::max(tipAlong, (p - w.elbowCoarse).dot(w.forearm.direction));
  }
  w.handTip = w.elbowCoarse + tipAlong * w.forearm.direction;
}

// Coronal projection and P2–P4 ([PM18] §3 (2), Fig. 5b).
Status coronalConstruction(Work& w, double& planeY) {
  const LandmarkOptions& o = *w.options;
  planeY = w.humerus.point.y();
  View view{Vector3d::UnitX(), Vector3d::UnitZ(), Vector3d::UnitY()};
  const double zLow = w.elbowCoarse.z() - 80.0;
  const double zHigh = w.trunkTop + 40.0;
  const double xHigh = std::max(w.elbowCoarse.x(), w.arm.root.x()) + 150.0;
  const Grid2 grid = Grid2::covering({-150.0, zLow}, {xHigh, zHigh}, o.silhouettePixelMm, 10.0);
  const DepthImage depth = renderDepth(w.mesh, view, grid, [&](int f) {
    const Vector3d c =
        (w.mesh.vertices.row(w.mesh.faces(f, 0)) + w.mesh.vertices.row(w.mesh.faces(f, 1)) +
         w.mesh.vertices.row(w.mesh.faces(f, 2)))
            .transpose() /
        3.0;
    if (w.isForearmOrHand(c)) return false;
    if (o.axilla == AxillaProjection::Anterior && c.y() < planeY) return false;
    return true;
  });
  const Silhouette sil = silhouetteOf(depth, 3.0 * o.silhouettePixelMm);
  CoronalDiagnostics& diag = w.diagnostics->coronal;
  diag.silhouette = maskImage(sil);
  diag.contour = sil.contourMm;

  // P2: the apex of the gap between the trunk's side and the arm's medial edge.
  Vector2d p2;
  double gapBelow = 0.0;
  if (const auto ov = w.overrideOf(LandmarkId::P2)) {
    p2 = Vector2d(ov->x(), ov->z());
  } else {
    const Vector3d hp = w.humerus.point, hd = w.humerus.direction;
    const auto axisX = [&](double z) { return hp.x() + (z - hp.z()) / hd.z() * hd.x(); };
    const double px = grid.pixelMm;
    double topZ = kNaN, topX = kNaN;
    std::vector<std::pair<double, double>> gaps;  // (z, width)
    const double zStart = w.elbowCoarse.z() + 1.5 * w.humerus.radiusMm;
    for (double z = zStart; z < zHigh; z += px) {
      const double xa = axisX(z);
      bool inside = sil.inside({xa, z});
      if (!inside) continue;
      double x = xa, gapStart = kNaN;
      bool found = false;
      for (; x > 0.0; x -= px) {
        const bool in = sil.inside({x, z});
        if (inside && !in) gapStart = x;
        if (!inside && in) {
          found = true;
          break;
        }
        inside = in;
      }
      if (found) {
        topZ = z;
        topX = 0.5 * (gapStart + x);
        gaps.emplace_back(z, gapStart - x);
      } else if (std::isfinite(topZ) && z - topZ > 15.0) {
        break;
      }
    }
    if (!std::isfinite(topZ))
      return fail(ErrorCode::LandmarkNotFound,
                  "P2: no axillary fold: the coronal silhouette shows no gap between the arm and "
                  "the trunk (arm abduction below 15°, or the arm touches the trunk?)");
    p2 = Vector2d(topX, topZ);
    for (const auto& [z, width] : gaps)
      if (std::abs(z - (topZ - 30.0)) < px) gapBelow = width;
  }
  w.put(LandmarkId::P2, Vector3d(p2.x(), planeY, p2.y()),
        LandmarkQuality{clamp01(gapBelow / 12.0), "axillary gap width 30 mm below the apex",
                        gapBelow, "mm"});

  // L3: L2 (vertical through P2) turned 45° toward the shoulder (or the neck).
  const double s = o.l3 == L3Sense::TowardShoulder ? 1.0 : -1.0;
  const Vector2d l3 = Vector2d(s, 1.0).normalized();
  diag.l3Direction = l3;
  Vector2d p3;
  double run = 0.0;
  if (const auto ov = w.overrideOf(LandmarkId::P3)) {
    p3 = Vector2d(ov->x(), ov->z());
  } else {
    bool entered = false, exited = false;
    Vector2d last = p2;
    for (double t = 0.0; t < 400.0; t += 0.5 * grid.pixelMm) {
      const Vector2d q = p2 + t * l3;
      const bool in = sil.inside(q);
      if (in) {
        last = q;
        if (t > 3.0) entered = true;
      } else if (entered) {
        exited = true;
        break;
      }
    }
    if (!exited)
      return fail(ErrorCode::LandmarkNotFound,
                  "P3: the line L3 from P2 never leaves the shoulder's silhouette (scan cropped "
                  "above the shoulder?)");
    p3 = last;
    run = (p3 - p2).norm();
  }
  w.put(LandmarkId::P3, Vector3d(p3.x(), planeY, p3.y()),
        LandmarkQuality{clamp01(run / 40.0), "P2–P3 distance along L3", run, "mm"});

  Vector2d p4;
  if (const auto ov = w.overrideOf(LandmarkId::P4)) {
    p4 = Vector2d(ov->x(), ov->z());
  } else if (o.p4 == P4Reading::Midpoint) {
    p4 = 0.5 * (p2 + p3);  // reading (a)
  } else {
    p4 = Vector2d(p2.x(), p3.y());  // reading (b): L2 ∩ horizontal through P3
  }
  const double c4 = std::min(w.result->quality[LandmarkId::P2].confidence,
                             w.result->quality[LandmarkId::P3].confidence);
  w.put(LandmarkId::P4, Vector3d(p4.x(), planeY, p4.y()),
        LandmarkQuality{c4, fmt::format("construction ({})", p4ReadingName(o.p4)), c4, ""});
  diag.p2 = p2;
  diag.p3 = p3;
  diag.p4 = p4;
  return {};
}

// P5, P6 where A2 pierces the deltoid, and P4′ between them ([PM18] §3 (3)).
Status shoulderCentre(Work& w) {
  const Vector3d p4 = w.landmarkW(LandmarkId::P4);
  const Mesh local = subMesh(
      w.mesh, [&](const Vector3d& c) { return std::hypot(c.x() - p4.x(), c.z() - p4.z()) < 40.0; });
  const std::vector<double> hits = lineHits(local, p4, Vector3d::UnitY());
  double front = kNaN, back = kNaN;
  for (double t : hits) {
    if (t > 0 && !std::isfinite(front)) front = t;
    if (t < 0) back = t;
  }
  // A hole where the line leaves the skin: take the extreme samples within 6 mm of the line.
  bool fallback = false;
  if (!std::isfinite(front) || !std::isfinite(back)) {
    fallback = true;
    for (Eigen::Index i = 0; i < w.points.rows(); ++i) {
      const Vector3d p = w.points.row(i).transpose();
      if (std::hypot(p.x() - p4.x(), p.z() - p4.z()) > 6.0) continue;
      const double t = p.y() - p4.y();
      if (t > 0 && !std::isfinite(front)) front = t;
      if (t > 0) front = std::max(front, t);
      if (t < 0) back = std::isfinite(back) ? std::min(back, t) : t;
    }
  }
  Vector3d p5 = p4 + front * Vector3d::UnitY(), p6 = p4 + back * Vector3d::UnitY();
  if (auto ov = w.overrideOf(LandmarkId::P5)) p5 = *ov;
  if (auto ov = w.overrideOf(LandmarkId::P6)) p6 = *ov;
  if (!p5.allFinite() || !p6.allFinite())
    return fail(ErrorCode::LandmarkNotFound,
                "P5/P6: the line A2 through P4 does not meet the deltoid surface in front and "
                "behind (P4 outside the shoulder? a hole in the scan there?)");
  const double thickness = (p5 - p6).norm();
  const double c = (fallback ? 0.6 : 1.0) * (thickness > 50.0 && thickness < 200.0 ? 1.0 : 0.3);
  w.put(LandmarkId::P5, p5,
        {c, fallback ? "nearest samples (hole on the line)" : "line hit", front, "mm"});
  w.put(LandmarkId::P6, p6,
        {c, fallback ? "nearest samples (hole on the line)" : "line hit", -back, "mm"});
  Vector3d p4p = p6 + w.options->ghDepthFraction * (p5 - p6);
  LandmarkQuality q{c, "shoulder thickness along A2", thickness, "mm"};
  if (w.options->gh == GhRule::HumerusAxis) {
    // A3 runs through P4′ and A2 through P4, so in the coronal view the GH centre is where the
    // humeral axis (fitted to the upper arm's sections) passes nearest P4; its depth stays the
    // middle of the deltoid along A2 (the arm's fitted axis tilts a few degrees in depth, which
    // over the 25 cm to the shoulder would move the centre by centimetres). The figure is the
    // coronal distance from P4 to the humeral axis.
    const Vector3d hp = w.humerus.point, hd = w.humerus.direction;
    const Vector2d a(hp.x(), hp.z()), d = Vector2d(hd.x(), hd.z()).normalized();
    const Vector2d p(p4.x(), p4.z());
    if (std::hypot(hd.x(), hd.z()) > 0.5) {
      const Vector2d foot = a + (p - a).dot(d) * d;
      const double gap = (foot - p).norm();
      p4p = Vector3d(foot.x(), p4p.y(), foot.y());
      q = {c * clamp01(1.5 - gap / 40.0), "coronal distance from P4 to the humeral axis", gap,
           "mm"};
    }
  }
  if (auto ov = w.overrideOf(LandmarkId::P4Prime)) p4p = *ov;
  w.put(LandmarkId::P4Prime, p4p, q);
  return {};
}

// The relief of a height map: fine minus coarse Gaussian smoothing (a difference of Gaussians at
// the bulge scale), mm.
std::vector<float> relief(const DepthImage& d, double bulgeMm) {
  const double px = d.grid.pixelMm;
  const std::vector<float> fine =
      smoothMissing(d.depth, d.grid.width, d.grid.height, 0.4 * bulgeMm / px);
  const std::vector<float> coarse =
      smoothMissing(d.depth, d.grid.width, d.grid.height, 2.0 * bulgeMm / px);
  std::vector<float> r(fine.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < r.size(); ++i)
    if (std::isfinite(fine[i]) && std::isfinite(coarse[i])) r[i] = fine[i] - coarse[i];
  return r;
}

// P1: the SC bulge on the scanned side, the one of the symmetric pair either side of the jugular
// notch ([PM18] §3 (1)).
Status sternoclavicular(Work& w, double p2z) {
  const LandmarkOptions& o = *w.options;
  // Anterior midline profile: the jugular notch is where it recedes fastest going up.
  std::vector<std::pair<double, double>> profile;
  for (double z = p2z - 40.0; z < w.trunkTop + 60.0; z += 5.0) {
    double best = kNaN;
    for (Eigen::Index i = 0; i < w.points.rows(); ++i) {
      const Vector3d p = w.points.row(i).transpose();
      if (std::abs(p.x()) > 12.0 || std::abs(p.z() - z) > 2.5) continue;
      if (w.isForearmOrHand(p)) continue;
      if (!std::isfinite(best) || p.y() > best) best = p.y();
    }
    if (std::isfinite(best)) profile.emplace_back(z, best);
  }
  // The neck is the deepest part of the profile above the axilla (the chin, when present, comes
  // forward again above it); the notch is the knee between the sloping chest and the neck: where
  // the profile's slope increases most.
  double zNeck = kNaN, yNeck = 1e9;
  for (const auto& [z, y] : profile)
    if (z > p2z + 10.0 && z < p2z + 260.0 && y < yNeck) {
      yNeck = y;
      zNeck = z;
    }
  const auto yAt = [&](double z) {
    for (const auto& [zz, y] : profile)
      if (std::abs(zz - z) < 2.6) return y;
    return kNaN;
  };
  const auto slope = [&](double z) { return (yAt(z + 10.0) - yAt(z - 10.0)) / 20.0; };
  double notch = kNaN, bestKnee = -1e9;
  for (const auto& [z, y] : profile) {
    if (z < p2z + 10.0 || !(z <= zNeck + 5.0)) continue;
    const double knee = slope(z + 10.0) - slope(z - 10.0);
    if (std::isfinite(knee) && knee > bestKnee) {
      bestKnee = knee;
      notch = z;
    }
  }
  if (!std::isfinite(notch)) notch = std::min(w.trunkTop - 30.0, p2z + 120.0);
  if (std::getenv("EXOFIT_DEV_PROFILE")) {
    for (const auto& [z, y] : profile) fmt::print(stderr, "profile z {:.0f} y {:.1f}\n", z, y);
    fmt::print(stderr, "notch {:.0f} p2z {:.0f}\n", notch, p2z);
  }
  SternumDiagnostics& diag = w.diagnostics->sternum;
  diag.notchHeightMm = notch;

  const double zLo = notch - 100.0, zHi = notch + 40.0;
  const Grid2 grid = Grid2::covering({-90.0, zLo}, {90.0, zHi}, 1.0, 0.0);
  const DepthImage d = renderDepth(
      w.mesh, View{Vector3d::UnitX(), Vector3d::UnitZ(), Vector3d::UnitY()}, grid, [&](int f) {
        const Vector3d c =
            (w.mesh.vertices.row(w.mesh.faces(f, 0)) + w.mesh.vertices.row(w.mesh.faces(f, 1)) +
             w.mesh.vertices.row(w.mesh.faces(f, 2)))
                .transpose() /
            3.0;
        return std::abs(c.x()) < 130.0 && c.z() > zLo - 40.0 && c.z() < zHi + 40.0 &&
               c.y() > yNeck - 40.0 && !w.isForearmOrHand(c);
      });
  const std::vector<float> r = relief(d, o.bulgeScaleMm);
  diag.relief = toImage(grid, r);
  const auto at = [&](double x, double z) -> double {
    const Vector2d p = grid.toPixel({x, z});
    const int c = static_cast<int>(p.x()), row = static_cast<int>(p.y());
    if (c < 0 || row < 0 || c >= grid.width || row >= grid.height) return kNaN;
    return r[static_cast<std::size_t>(row) * grid.width + c];
  };
  const auto heightAt = [&](double x, double z) -> double {
    const Vector2d p = grid.toPixel({x, z});
    const int c = static_cast<int>(p.x()), row = static_cast<int>(p.y());
    if (!d.covered(c, row)) return kNaN;
    return d.at(c, row);
  };
  Vector2d bs(kNaN, kNaN), bo(kNaN, kNaN);
  double pairScore = -1e9;
  for (double x = 12.0; x <= 45.0; x += 1.0)
    for (double z = notch - 40.0; z <= notch + 5.0; z += 1.0) {
      const double a = at(x, z), b = at(-x, z);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      const double sc = std::min(a, b);
      if (sc > pairScore) {
        pairScore = sc;
        bs = {x, z};
        bo = {-x, z};
      }
    }
  Vector3d p1;
  double contrast = 0.0, mismatch = 0.0;
  bool ridgeEnd = false;
  if (const auto ov = w.overrideOf(LandmarkId::P1)) {
    p1 = *ov;
  } else {
    if (!std::isfinite(bs.x()))
      return fail(ErrorCode::LandmarkNotFound,
                  "P1: the sternum region (either side of the jugular notch) is not in the scan "
                  "(a hole or a crop over the upper chest?)");
    // Each bulge's own summit near the pair position; their mirror mismatch is the symmetry score.
    const auto summit = [&](Vector2d c) {
      Vector2d bestP = c;
      double bestV = at(c.x(), c.y());
      for (double dx = -8.0; dx <= 8.0; dx += 1.0)
        for (double dz = -8.0; dz <= 8.0; dz += 1.0) {
          const double v = at(c.x() + dx, c.y() + dz);
          if (std::isfinite(v) && v > bestV) {
            bestV = v;
            bestP = c + Vector2d(dx, dz);
          }
        }
      return bestP;
    };
    bs = summit(bs);
    bo = summit(bo);
    contrast = std::min(at(bs.x(), bs.y()), at(bo.x(), bo.y()));
    mismatch = (Vector2d(-bo.x(), bo.y()) - bs).norm();
    // No summit inside the window: the relief keeps rising along the clavicles, so there is no
    // distinct bulge. The SC joints are then taken at the medial ends of the two clavicle
    // ridges: where the relief, going medially from the ridge toward the notch, has fallen half
    // way to its value on the midline.
    if (bs.x() >= 44.0 || std::abs(bo.x()) >= 44.0) {
      ridgeEnd = true;
      const double z = 0.5 * (bs.y() + bo.y());
      const auto halfRise = [&](double sign) {
        const double top = at(sign * 45.0, z), mid = at(0.0, z);
        for (double x = 45.0; x >= 5.0; x -= 0.5)
          if (at(sign * x, z) < mid + 0.5 * (top - mid)) return Vector2d(sign * x, z);
        return Vector2d(sign * 5.0, z);
      };
      bs = halfRise(1.0);
      bo = halfRise(-1.0);
      mismatch = (Vector2d(-bo.x(), bo.y()) - bs).norm();
      contrast = std::min(at(45.0, z), at(-45.0, z)) - at(0.0, z);
    }
    const double h = heightAt(bs.x(), bs.y());
    p1 = Vector3d(bs.x(), std::isfinite(h) ? h : 0.0, bs.y());
  }
  diag.bulgeScanned = bs;
  diag.bulgeOther = bo;
  const double conf =
      (ridgeEnd ? 0.5 : 1.0) * clamp01(contrast / 1.5) * clamp01(1.0 - mismatch / 15.0);
  w.put(LandmarkId::P1, p1,
        {conf,
         fmt::format("{} (mirror mismatch {:.1f} mm)",
                     ridgeEnd ? "no distinct bulge; clavicle ridge rise" : "bulge contrast",
                     mismatch),
         contrast, "mm"});
  return {};
}

// P7: the olecranon, the bony bulge at the back of the bent elbow, found like P1 (the relief's
// summit); taken to the depth of the joint on the humerus axis ("olecranon base").
Status olecranon(Work& w) {
  const Vector3d e = w.elbowCoarse;
  const Vector3d out = (w.humerus.direction - w.forearm.direction).normalized();
  Vector3d apex = e;
  double best = -1e9;
  for (int i : w.arm.samples) {
    const Vector3d p = w.points.row(i).transpose();
    if ((p - e).norm() > 90.0) continue;
    const double v = (p - e).dot(out);
    if (v > best) {
      best = v;
      apex = p;
    }
  }
  const Vector3d uAxis = w.forearm.direction.cross(out).normalized();
  const Vector3d vAxis = out.cross(uAxis);
  const View view{uAxis, vAxis, out};
  const Vector2d c(uAxis.dot(apex), vAxis.dot(apex));
  const Grid2 grid = Grid2::covering(c.array() - 35.0, c.array() + 35.0, 1.0, 0.0);
  const DepthImage d = renderDepth(w.mesh, view, grid, [&](int f) {
    const Vector3d cc =
        (w.mesh.vertices.row(w.mesh.faces(f, 0)) + w.mesh.vertices.row(w.mesh.faces(f, 1)) +
         w.mesh.vertices.row(w.mesh.faces(f, 2)))
            .transpose() /
        3.0;
    return (cc - apex).norm() < 70.0;
  });
  const std::vector<float> r = relief(d, w.options->bulgeScaleMm);
  double bestR = -1e9;
  Vector3d skin = apex;
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col) {
      const float v = r[static_cast<std::size_t>(row) * grid.width + col];
      if (!std::isfinite(v) || v <= bestR) continue;
      const Vector2d q = grid.toMm(col + 0.5, row + 0.5);
      if ((q - c).norm() > 25.0) continue;
      bestR = v;
      skin = q.x() * uAxis + q.y() * vAxis + static_cast<double>(d.at(col, row)) * out;
    }
  w.result->auxiliaryMm["P7_skin"] = w.scanFromWork * skin;
  Vector3d p7 =
      w.humerus.point + (skin - w.humerus.point).dot(w.humerus.direction) * w.humerus.direction;
  if (auto ov = w.overrideOf(LandmarkId::P7)) p7 = *ov;
  const double contrast = std::max(0.0, bestR);
  w.put(LandmarkId::P7, p7, {clamp01(contrast / 1.5), "olecranon bulge contrast", contrast, "mm"});
  return {};
}

// Convex hull of 2D points (Andrew's monotone chain), counter-clockwise.
std::vector<Vector2d> convexHull2(std::vector<Vector2d> p) {
  std::ranges::sort(p, [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Vector2d> h(2 * p.size());
  std::size_t k = 0;
  const auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// P8: centre of the narrowest forearm section before the hand widens ([PM18] §3 (5)).
Status wristCentre(Work& w) {
  const Vector3d e = w.elbowCoarse, d = w.forearm.direction;
  const double len = (w.handTip - e).dot(d);
  const Mesh local = subMesh(w.mesh, [&](const Vector3d& c) {
    const double t = (c - e).dot(d);
    return t > 0.2 * len && t < len + 10.0 && ((c - e) - t * d).norm() < 120.0;
  });
  const Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  struct Section {
    double t, girth;  // girth: perimeter of the section's convex hull, mm
    Vector3d centre;  // the hull's centroid
    Vector3d onAxis;  // where the forearm axis crosses the section
  };
  std::vector<Section> sections;
  // The forearm axis is followed from section to section (the forearm may bend at the wrist).
  Vector3d axisPoint = w.forearm.point + (e - w.forearm.point).dot(d) * d;
  for (double t = 0.35 * len; t <= 0.8 * len; t += 4.0) {
    const Vector3d c = axisPoint + t * d;
    std::vector<Segment2> segs;
    for (const Segment3& s : slicePlane(local, c, d)) {
      const Vector2d a((s[0] - c).dot(e1), (s[0] - c).dot(e2)),
          b((s[1] - c).dot(e1), (s[1] - c).dot(e2));
      if (a.norm() < 90.0 && b.norm() < 90.0) segs.push_back({a, b});
    }
    // The whole section's convex hull: fingers and scan holes must not shrink it.
    std::vector<Vector2d> pts;
    for (const Segment2& sg : segs) {
      pts.push_back(sg[0]);
      pts.push_back(sg[1]);
    }
    if (pts.size() < 12) continue;
    const std::vector<Vector2d> hull = convexHull2(pts);
    double area = 0.0, girth = 0.0;
    Vector2d centroid = Vector2d::Zero();
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Vector2d& p = hull[i];
      const Vector2d& q = hull[(i + 1) % hull.size()];
      const double cr = p.x() * q.y() - q.x() * p.y();
      area += cr;
      girth += (q - p).norm();
      centroid += cr * (p + q);
    }
    if (std::abs(area) < 200.0) continue;
    centroid /= 3.0 * area;
    area = 0.5 * std::abs(area);
    if (centroid.norm() > 40.0) continue;
    sections.push_back({t, girth, c + centroid.x() * e1 + centroid.y() * e2, c});
  }
  Vector3d p8;
  double depthRatio = 0.0, dataEnd = 0.0;
  if (const auto ov = w.overrideOf(LandmarkId::P8)) {
    p8 = *ov;
  } else {
    if (sections.size() < 5)
      return fail(
          ErrorCode::LandmarkNotFound,
          "P8: too few forearm sections near the wrist (forearm cropped, or a large hole?)");
    // The wrist is where the hand begins: the distal end of the run of sections whose girth is
    // within 5 % of the smallest (the anthropometric wrist circumference, ISO 7250-1). The
    // narrowest section alone lies 5-30 mm proximal of the wrist joint on a forearm that tapers
    // into it, and wanders along that flat run with the scan's noise. Girth is the hull's
    // perimeter over a 3-section running mean; unlike the area it does not fall again over the
    // flat palm and fingers, whose sections are wide but thin.
    std::vector<double> smooth(sections.size(), 1e18);
    for (std::size_t k = 1; k + 1 < sections.size(); ++k)
      smooth[k] = (sections[k - 1].girth + sections[k].girth + sections[k + 1].girth) / 3.0;
    std::size_t narrowest = 1;
    for (std::size_t k = 1; k + 1 < sections.size(); ++k)
      if (smooth[k] < smooth[narrowest]) narrowest = k;
    const double bestG = smooth[narrowest];
    std::size_t bestK = narrowest;
    while (bestK + 2 < sections.size() && smooth[bestK + 1] <= (1.0 + kWristRunRise) * bestG)
      ++bestK;
    double beyond = 0.0;
    for (std::size_t k = bestK; k < sections.size(); ++k)
      beyond = std::max(beyond, sections[k].girth);
    depthRatio = beyond / std::max(bestG, 1.0) - 1.0;
    dataEnd = sections.back().t - sections[bestK].t;
    // The hull's centroid leans toward whatever the section also cuts (the thumb's base, a
    // bulge of the wrist bones); the forearm axis fitted to the sections proximal of it does not.
    p8 = w.options->wrist == WristRule::ForearmAxis ? sections[bestK].onAxis
                                                    : sections[bestK].centre;
  }
  LandmarkQuality q{clamp01(depthRatio / 0.15), "section girth rise from the wrist to the hand",
                    depthRatio, ""};
  // No hand beyond the narrowest section: the scan lost it (cropped, or cut off by a ring of
  // holes and dropped as debris). The wrist is then only where the forearm's data ends.
  if (!w.overrides->positionsMm.contains(LandmarkId::P8) && depthRatio < kNoHandRise)
    w.result->warnings.push_back(fmt::format(
        "P8: no hand in the scan beyond the narrowest forearm section ({:.0f} mm of data past it, "
        "girth rising {:.0f} %): the hand is cropped or missing, so the wrist cannot be told from "
        "where the forearm's data ends; check P8 or place it by hand (--override)",
        dataEnd, 100.0 * depthRatio));
  w.put(LandmarkId::P8, p8, q);
  return {};
}

// Straight line fitted to 2D points by least squares: point and unit direction.
std::pair<Vector2d, Vector2d> fitLine2(const std::vector<Vector2d>& pts) {
  Vector2d mean = Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(std::max<std::size_t>(pts.size(), 1));
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) c += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(c);
  return {mean, eig.eigenvectors().col(1)};
}

std::optional<Vector2d> intersect2(const std::pair<Vector2d, Vector2d>& a,
                                   const std::pair<Vector2d, Vector2d>& b) {
  const double den = a.second.x() * b.second.y() - a.second.y() * b.second.x();
  if (std::abs(den) < 1e-6) return std::nullopt;
  const Vector2d w = b.first - a.first;
  const double s = (w.x() * b.second.y() - w.y() * b.second.x()) / den;
  return a.first + s * a.second;
}

// P9, P10 (elbow fold corners in the shoulder rotation plane), L6, P11 and A5 ([PM18] §3 (5)).
Status elbowFold(Work& w) {
  const Vector3d p4p = w.landmarkW(LandmarkId::P4Prime), p7 = w.landmarkW(LandmarkId::P7),
                 p8 = w.landmarkW(LandmarkId::P8);
  const Vector3d u = (p7 - p4p).normalized();
  Vector3d n = u.cross(p8 - p7);
  if (n.norm() < 1e-6)
    return fail(ErrorCode::LandmarkNotFound,
                "P9/P10: the wrist lies on A3, so the shoulder rotation plane is undefined (elbow "
                "straight?)");
  n.normalize();
  const Vector3d v = n.cross(u);
  const auto inPlane = [&](const Vector3d& p) {
    return Vector2d((p - p7).dot(u), (p - p7).dot(v));
  };
  const Grid2 grid = Grid2::covering({-220.0, -120.0}, {120.0, 220.0}, 1.0, 0.0);
  const double slab = 1.25 * std::max({w.humerus.radiusMm, w.forearm.radiusMm, 30.0});
  // The mesh in plane coordinates (u, v, n) about P7, seen along n: a slab of the arm either side
  // of the plane, so holes in the section (the inner elbow is often occluded) do not open it.
  Mesh planeMesh;
  planeMesh.faces = w.mesh.faces;
  Eigen::Matrix3d r;
  r.row(0) = u.transpose();
  r.row(1) = v.transpose();
  r.row(2) = n.transpose();
  planeMesh.vertices = (w.mesh.vertices.rowwise() - p7.transpose()) * r.transpose();
  const DepthImage d = renderDepth(
      planeMesh, View{Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()}, grid, [&](int f) {
        const Vector3d c = (planeMesh.vertices.row(planeMesh.faces(f, 0)) +
                            planeMesh.vertices.row(planeMesh.faces(f, 1)) +
                            planeMesh.vertices.row(planeMesh.faces(f, 2)))
                               .transpose() /
                           3.0;
        return std::abs(c.z()) < slab && c.norm() < 260.0;
      });
  const Silhouette sil = silhouetteOf(d, 6.0);
  ElbowDiagnostics& diag = w.diagnostics->elbow;
  diag.silhouette = maskImage(sil);
  diag.contour = sil.contourMm;
  diag.p4prime = inPlane(p4p);
  diag.p8 = inPlane(p8);

  const Vector2d fDir = inPlane(p8).normalized();  // forearm direction in the plane
  const double rU = std::max(w.humerus.radiusMm, 25.0), rF = std::max(w.forearm.radiusMm, 20.0);
  std::vector<Vector2d> upperFront, upperBack, foreInner, foreOuter;
  // Upper-arm edges: columns along A3 proximal of the elbow, the run through v = 0.
  for (double uu = -3.5 * rU - 40.0; uu <= -1.2 * rU - 10.0; uu += 1.0) {
    if (!sil.inside({uu, 0.0})) continue;
    double hi = 0.0, lo = 0.0;
    while (hi < 150.0 && sil.inside({uu, hi + 1.0})) hi += 1.0;
    while (lo > -150.0 && sil.inside({uu, lo - 1.0})) lo -= 1.0;
    upperFront.emplace_back(uu, hi);
    upperBack.emplace_back(uu, lo);
  }
  // Forearm edges: across the forearm, along its projected axis.
  const Vector2d across(-fDir.y(), fDir.x());  // points proximally (toward −u) when fDir ≈ +v
  const Vector2d inward = across.dot(Vector2d(-1, 0)) > 0 ? across : Vector2d(-across);
  for (double t = 1.5 * rF + 20.0; t <= 1.5 * rF + 90.0; t += 1.0) {
    const Vector2d c = t * fDir;
    if (!sil.inside(c)) continue;
    double a = 0.0, b = 0.0;
    while (a < 150.0 && sil.inside(c + (a + 1.0) * inward)) a += 1.0;
    while (b < 150.0 && sil.inside(c - (b + 1.0) * inward)) b += 1.0;
    foreInner.push_back(c + a * inward);
    foreOuter.push_back(c - b * inward);
  }
  if (upperFront.size() < 10 || foreInner.size() < 10)
    return fail(ErrorCode::LandmarkNotFound,
                "P9/P10: the upper arm or forearm edges are not seen in the shoulder rotation "
                "plane (elbow cropped or a large hole at the elbow?)");
  const auto lUF = fitLine2(upperFront), lUB = fitLine2(upperBack), lFI = fitLine2(foreInner),
             lFO = fitLine2(foreOuter);
  for (const auto& l : {lUF, lUB, lFI, lFO})
    diag.edgeLines.push_back({l.first - 80.0 * l.second, l.first + 80.0 * l.second});
  const auto inner = intersect2(lUF, lFI), outer = intersect2(lUB, lFO);
  if (!inner || !outer)
    return fail(ErrorCode::LandmarkNotFound,
                "P9/P10: the arm edges at the elbow are parallel (elbow straight?)");
  const auto nearestContour = [&](const Vector2d& q) {
    Vector2d best = q;
    double bd = 1e18;
    for (const auto& c : sil.contourMm)
      if ((c - q).squaredNorm() < bd) {
        bd = (c - q).squaredNorm();
        best = c;
      }
    return std::pair{best, std::sqrt(bd)};
  };
  auto [p9, r9] = nearestContour(*inner);
  auto [p10, r10] = nearestContour(*outer);
  const auto toW = [&](const Vector2d& q) -> Vector3d { return p7 + q.x() * u + q.y() * v; };
  if (auto ov = w.overrideOf(LandmarkId::P9)) {
    p9 = inPlane(*ov);
    r9 = 0.0;
  }
  if (auto ov = w.overrideOf(LandmarkId::P10)) {
    p10 = inPlane(*ov);
    r10 = 0.0;
  }
  w.put(LandmarkId::P9, toW(p9),
        {clamp01(1.0 - r9 / 20.0), "contour to edge-corner distance", r9, "mm"});
  w.put(LandmarkId::P10, toW(p10),
        {clamp01(1.0 - r10 / 30.0), "contour to edge-corner distance", r10, "mm"});
  // P11 = A3 ∩ L6: A3 is the in-plane line v = 0.
  Vector2d p11(kNaN, 0.0);
  double angle = 0.0;
  if (std::abs(p10.y() - p9.y()) > 1e-6) {
    const double s = -p9.y() / (p10.y() - p9.y());
    p11 = Vector2d(p9.x() + s * (p10.x() - p9.x()), 0.0);
    angle = std::abs(std::atan2(p10.y() - p9.y(), p10.x() - p9.x()));
  }
  LandmarkQuality q11{clamp01(std::abs(std::sin(angle)) / 0.5),
                      "sine of the angle between L6 and A3", std::abs(std::sin(angle)), ""};
  if (w.options->elbow == ElbowRule::AxesCrossing) {
    // The hinge centre lies on both long axes: where the humerus and forearm axes (fitted to
    // the sections) come closest, taken onto A3. The figure is the gap between the two axes.
    const auto [crossing, gap] =
        closestApproach(w.humerus.point, w.humerus.direction, w.forearm.point, w.forearm.direction);
    p11 = Vector2d(inPlane(crossing).x(), 0.0);
    q11 = {clamp01(1.5 - gap / 20.0), "gap between the humerus and forearm axes", gap, "mm"};
  }
  Vector3d p11w = toW(p11);
  if (auto ov = w.overrideOf(LandmarkId::P11)) {
    p11w = *ov;
    p11 = inPlane(*ov);
  }
  if (!p11w.allFinite()) return fail(ErrorCode::LandmarkNotFound, "P11: L6 is parallel to A3");
  w.put(LandmarkId::P11, p11w, q11);
  diag.p9 = p9;
  diag.p10 = p10;
  diag.p11 = p11;
  return {};
}

void buildAxes(Work& w) {
  const Vector3d p1 = w.landmarkW(LandmarkId::P1), p4 = w.landmarkW(LandmarkId::P4),
                 p4p = w.landmarkW(LandmarkId::P4Prime), p7 = w.landmarkW(LandmarkId::P7),
                 p8 = w.landmarkW(LandmarkId::P8), p11 = w.landmarkW(LandmarkId::P11);
  const Vector3d y = Vector3d::UnitY();
  const Vector3d a3 = (p7 - p4p).normalized();
  Vector3d a4 = a3.cross(y).normalized();  // orthogonal to A2 and A3 ([PM18] §3 (4))
  if (a4.x() < 0) a4 = -a4;
  Vector3d a5 = a3.cross(p8 - p7).normalized();  // normal of the shoulder rotation plane
  if (a5.x() < 0) a5 = -a5;
  AxisSet& axes = w.result->axes;
  axes.a1 = w.axisToScan(p1, y);
  axes.a2 = w.axisToScan(p4, y);
  axes.a3 = w.axisToScan(p4p, a3);
  axes.a4 = w.axisToScan(p4p, a4);
  axes.a5 = w.axisToScan(p11, a5);
  w.result->joints = JointCentres{
      .scMm = w.scanFromWork * (p1 - w.options->scDepthMm * y),
      .ghMm = w.scanFromWork * p4p,
      .elbowMm = w.scanFromWork * p11,
      .wristMm = w.scanFromWork * p8,
  };
}

// Where A1 leaves the back: the most posterior crossing of the line through P1 along the coronal
// normal (spec §3.1: the back plate). A hole there falls back to the most posterior surface
// samples within 8 mm of the line; nullopt when the back is not in the scan.
std::optional<Vector3d> backPlate(const Work& w) {
  const Vector3d p1 = w.landmarkW(LandmarkId::P1);
  const Mesh local = subMesh(
      w.mesh, [&](const Vector3d& c) { return std::hypot(c.x() - p1.x(), c.z() - p1.z()) < 30.0; });
  const std::vector<double> hits = lineHits(local, p1, Vector3d::UnitY());
  if (!hits.empty() && hits.front() < -40.0) return p1 + hits.front() * Vector3d::UnitY();
  double back = kNaN;
  for (Eigen::Index i = 0; i < w.points.rows(); ++i) {
    const Vector3d p = w.points.row(i).transpose();
    if (std::hypot(p.x() - p1.x(), p.z() - p1.z()) > 8.0) continue;
    const double t = p.y() - p1.y();
    if (t < -40.0 && !(t >= back)) back = t;
  }
  if (!std::isfinite(back)) return std::nullopt;
  return p1 + back * Vector3d::UnitY();
}

// The upper arm's half-thickness about A3 at `fraction` of GH → elbow (spec §3.1: t, the A3 ring
// radius): in the section normal to A3, the distance from A3 to the first skin crossing in each
// 5° sector, median-smoothed over three sectors, largest over the sectors. NaN when fewer than
// 60 % of the sectors see skin (a hole or a crop across the arm).
double halfThickness(const Mesh& arm, const Vector3d& centre, const Vector3d& axis) {
  constexpr int kSectors = 72;
  const Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  std::array<double, kSectors> nearest;
  nearest.fill(kNaN);
  for (const Segment3& s : slicePlane(arm, centre, axis)) {
    const double len = (s[1] - s[0]).norm();
    const int steps = 1 + static_cast<int>(len / 1.0);
    for (int k = 0; k <= steps; ++k) {
      const Vector3d q = s[0] + (s[1] - s[0]) * (static_cast<double>(k) / steps) - centre;
      const double r = q.norm();
      if (r > 150.0) continue;
      double a = std::atan2(q.dot(e2), q.dot(e1));
      if (a < 0) a += 2.0 * std::numbers::pi;
      const int b =
          std::min(kSectors - 1, static_cast<int>(a / (2.0 * std::numbers::pi) * kSectors));
      if (!(r >= nearest[static_cast<std::size_t>(b)])) nearest[static_cast<std::size_t>(b)] = r;
    }
  }
  int seen = 0;
  for (double r : nearest) seen += std::isfinite(r) ? 1 : 0;
  if (seen < 0.6 * kSectors) return kNaN;
  double largest = 0.0;
  for (int b = 0; b < kSectors; ++b) {
    const auto at = [&](int d) {
      return nearest[static_cast<std::size_t>((b + d + kSectors) % kSectors)];
    };
    const double l = at(-1), c = at(0), r = at(1);
    double m = kNaN;  // median of the finite ones among the three
    if (std::isfinite(l) && std::isfinite(c) && std::isfinite(r))
      m = std::max(std::min(l, c), std::min(std::max(l, c), r));
    else if (std::isfinite(c))
      m = std::isfinite(l) ? std::min(l, c) : std::isfinite(r) ? std::min(r, c) : c;
    if (std::isfinite(m)) largest = std::max(largest, m);
  }
  return largest;
}

// The back plate and t (spec §3.1) for the parameter stage; a warning when the scan lacks them.
void parameterMeasures(Work& w) {
  const auto plate = backPlate(w);
  if (!plate) {
    w.result->warnings.push_back(
        "back plate: the line A1 through P1 does not meet the back (the back is not in the "
        "scan); exofit params needs it: scan the back behind the sternum");
    return;
  }
  const Vector3d gh = w.landmarkW(LandmarkId::P4Prime), el = w.landmarkW(LandmarkId::P11);
  const Vector3d a3 = (w.landmarkW(LandmarkId::P7) - gh).normalized();
  const double d3 = (el - gh).norm();
  const Mesh arm = subMesh(w.mesh, [&](const Vector3d& c) {
    const double t = (c - gh).dot(a3);
    return t > 0.15 * d3 && t < 0.85 * d3 && ((c - gh) - t * a3).norm() < 160.0;
  });
  ParameterMeasures m;
  m.backPlateMm = w.scanFromWork * *plate;
  m.ringFraction = w.options->ringFraction;
  for (int k = 0; k <= 8; ++k) {
    const double f = 0.3 + 0.05 * k;
    const double r = halfThickness(arm, gh + f * d3 * a3, a3);
    if (std::isfinite(r)) m.halfThicknessProfile.emplace_back(f, r);
  }
  const double atRing = halfThickness(arm, gh + m.ringFraction * d3 * a3, a3);
  m.upperArmHalfThicknessMm = std::isfinite(atRing) ? atRing : halfThicknessAt(m, m.ringFraction);
  if (!std::isfinite(atRing) && m.halfThicknessProfile.empty()) {
    w.result->warnings.push_back(
        "t: no complete upper-arm section between 30 % and 70 % of GH → elbow (a hole or a "
        "crop across the upper arm); exofit params needs the upper-arm half-thickness");
    return;
  }
  w.result->parameterMeasures = m;
}

}  // namespace

Result<LandmarkDetection> detectLandmarks(const Mesh& scanMm, const LandmarkOptions& options,
                                          const LandmarkOverrides& overrides,
                                          const ProgressCallback& progress,
                                          LandmarkDiagnostics* partial, const BodyFrameMemo* memo) {
  const auto report = [&](std::string_view stage, double f) {
    if (progress) progress(stage, f);
  };
  if (!(options.ghDepthFraction >= 0.0 && options.ghDepthFraction <= 1.0))
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("GH depth fraction {} is outside 0 (P6) … 1 (P5)", options.ghDepthFraction));
  report("body frame", 0.0);
  LandmarkDetection out;
  out.result.options = options;
  std::optional<std::string> kept;
  if (memo && memo->read) kept = memo->read();
  std::optional<BodyAnalysis> known =
      kept ? decodeBodyAnalysis(*kept, scanMm, options) : std::nullopt;
  Result<BodyAnalysis> body =
      known ? Result<BodyAnalysis>(std::move(*known)) : analyseBody(scanMm, options);
  if (!body) return std::unexpected(body.error());
  if (!known && memo && memo->keep)
    if (Status s = memo->keep(encodeBodyAnalysis(*body)); !s) return std::unexpected(s.error());
  // Whatever happens below, the caller's `partial` gets the diagnostics gathered so far.
  struct Publish {
    LandmarkDiagnostics* target;
    const LandmarkDiagnostics& source;
    ~Publish() {
      if (target) *target = source;
    }
  } publish{partial, out.diagnostics};
  const BodyAnalysis& b = *body;
  out.result.frame.side = b.side;
  out.result.frame.confidence = b.confidence;
  out.result.frameGiven = options.givenFrame.has_value();
  Eigen::Matrix3d bodyFromScanR;
  bodyFromScanR.row(0) = b.right.transpose();
  bodyFromScanR.row(1) = b.anterior.transpose();
  bodyFromScanR.row(2) = b.up.transpose();
  out.result.frame.bodyFromScan = makeRigid(bodyFromScanR, -(bodyFromScanR * b.originMm));
  if (options.givenFrame) out.result.frame.bodyFromScan = options.givenFrame->bodyFromScan;
  out.diagnostics.frameNotes = b.notes;
  report("body frame", 1.0);

  Work w;
  w.options = &options;
  w.overrides = &overrides;
  w.result = &out.result;
  w.diagnostics = &out.diagnostics;
  Eigen::Matrix3d workR = bodyFromScanR;
  workR.row(0) *= lateralSign(b.side);
  w.workFromScan.linear() = workR;
  w.workFromScan.translation() = -(workR * b.originMm);
  w.scanFromWork = w.workFromScan.inverse();
  out.diagnostics.workFromScan = w.workFromScan;
  w.mesh.faces = scanMm.faces;
  w.mesh.vertices =
      (scanMm.vertices * workR.transpose()).rowwise() + w.workFromScan.translation().transpose();
  w.points =
      (b.sample.points * workR.transpose()).rowwise() + w.workFromScan.translation().transpose();
  w.part = b.part;
  w.arm = b.arm;
  const auto toW = [&](Vector3d& p) { p = w.workFromScan * p; };
  toW(w.arm.root);
  toW(w.arm.elbow);
  toW(w.arm.upperPoint);
  toW(w.arm.forePoint);
  for (auto& p : w.arm.centreline) toW(p);
  w.arm.upperDir = workR * w.arm.upperDir;
  w.arm.foreDir = workR * w.arm.foreDir;
  w.trunkTop = b.trunkTopMm;
  for (Eigen::Index i = 0; i < w.points.rows(); ++i)
    if (b.part[static_cast<std::size_t>(i)] == Part::Trunk)
      w.trunkTop = std::max(w.trunkTop, w.points(i, 2));

  report("arm axes", 0.0);
  fitArmAxes(w);
  report("shoulder (P2–P6)", 0.2);
  double planeY = 0.0;
  if (Status s = coronalConstruction(w, planeY); !s) return std::unexpected(s.error());
  if (Status s = shoulderCentre(w); !s) return std::unexpected(s.error());
  report("sternum (P1)", 0.4);
  if (Status s = sternoclavicular(w, out.diagnostics.coronal.p2.y()); !s)
    return std::unexpected(s.error());
  report("elbow and wrist (P7–P11)", 0.6);
  if (Status s = olecranon(w); !s) return std::unexpected(s.error());
  if (Status s = wristCentre(w); !s) return std::unexpected(s.error());
  if (Status s = elbowFold(w); !s) return std::unexpected(s.error());
  buildAxes(w);
  parameterMeasures(w);
  report("elbow and wrist (P7–P11)", 1.0);

  double minConf = 1.0;
  for (const auto& [id, q] : out.result.quality) {
    minConf = std::min(minConf, q.confidence);
    if (q.confidence < options.minConfidence)
      out.result.warnings.push_back(fmt::format("{}: low confidence {:.2f} ({} {:.2f}{})",
                                                landmarkName(id), q.confidence, q.figure, q.value,
                                                q.unit.empty() ? "" : " " + q.unit));
  }
  if (b.confidence < options.minConfidence)
    out.result.warnings.push_back(fmt::format("body frame: low confidence {:.2f}", b.confidence));
  out.result.overallConfidence = minConf * b.confidence;
  out.result.status =
      out.result.warnings.empty() ? DetectionStatus::Ok : DetectionStatus::LowConfidence;
  return out;
}

}  // namespace exofit::landmarks
