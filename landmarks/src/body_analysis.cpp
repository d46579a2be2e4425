// SPDX-License-Identifier: GPL-3.0-or-later
// Body frame and segmentation (spec §1). The scan arrives in any orientation, so the frame is
// found from shape alone:
//   1. vertical: the trunk is a tube, so its surface normals avoid the tube's axis: the axis is
//      the direction of least normal variance (smallest eigenvector of Σ a·n·nᵀ);
//   2. lateral: the normal of the mid-sagittal plane, the best mirror symmetry of the surface
//      about a vertical plane (trimmed nearest-neighbour residual, refined by reflective ICP);
//   3. horizontal sections give the trunk (the region the mid-sagittal plane crosses); what is
//      left splits into limbs, each reduced to a centre line from its root at the trunk;
//   4. signs: the posed humerus points down from the shoulder (abduction < 90°) and the 90°-bent
//      forearm points forward ([PM18] §3 scan posture), so the limb in the scan posture fixes
//      superior and anterior; right = anterior × superior, and the side is where that limb is.
#include "body_analysis.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <numeric>
#include <queue>
#include <type_traits>

#include "image_analysis.h"
#include "mesh_queries.h"

namespace exofit::landmarks::detail {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// The squared distance from the mirror image of each point of `subset` to the sample and its
// nearest sample point, exact for at least the `keep` nearest images; the others may be left at
// the grid's certain radius² (partner −1). Near the surface the index's grid answers exactly; the
// reflected arm and a wrong candidate plane put many images far from any point, and those go to
// the k-d tree only when fewer than `keep` images were certain (otherwise they cannot be among
// the nearest `keep`: every uncertain image is at least that radius away) and `exact` is set.
// Without `exact` the uncertain images keep the radius, a lower bound of their distance.
struct MirrorImages {
  std::vector<double> d2;
  std::vector<int> partner;
  bool lowerBound = false;  // some of the `keep` nearest are only bounded from below
};

MirrorImages mirrorImages(const SurfaceSample& s, const PointIndex& index,
                          const std::vector<int>& subset, const Eigen::Vector3d& n, double d,
                          std::size_t keep, bool exact = true) {
  const double radius2 = index.certainRadiusMm() * index.certainRadiusMm();
  MirrorImages out{std::vector<double>(subset.size(), radius2),
                   std::vector<int>(subset.size(), -1)};
  const auto image = [&](std::size_t k) -> Eigen::Vector3d {
    const Eigen::Vector3d p = s.points.row(subset[k]);
    return p - 2.0 * (n.dot(p) - d) * n;
  };
  std::vector<char> certain(subset.size(), 0);
  tbb::parallel_for(std::size_t(0), subset.size(), [&](std::size_t k) {
    if (const auto hit = index.nearestIfNear(image(k))) {
      out.partner[k] = hit->first;
      out.d2[k] = hit->second;
      certain[k] = 1;
    }
  });
  const auto near = static_cast<std::size_t>(
      std::ranges::count_if(out.d2, [&](double v) { return v < radius2; }));
  if (near >= keep) return out;
  if (!exact) {
    out.lowerBound = true;
    return out;
  }
  tbb::parallel_for(std::size_t(0), subset.size(), [&](std::size_t k) {
    if (certain[k]) return;
    const auto [j, d2] = index.nearest(image(k));
    out.partner[k] = j;
    out.d2[k] = d2;
  });
  return out;
}

// Σ area · n nᵀ over the samples that `take` accepts: its least eigenvector is the direction the
// normals avoid (a tube's axis).
template <class Filter>
Eigen::Matrix3d normalScatter(const SurfaceSample& s, Filter take) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!take(i)) continue;
    const Eigen::Vector3d n = s.normals.row(i);
    m += s.area[static_cast<std::size_t>(i)] * n * n.transpose();
  }
  return m;
}

// Trimmed mean distance between the reflected subset and the sample (mm). With `exact` false the
// result may be a lower bound only (`*bounded` is then set): the trimmed mean of the known
// distances and the grid radius for the rest, which can only be smaller than the true one.
double mirrorResidual(const SurfaceSample& s, const PointIndex& index,
                      const std::vector<int>& subset, const Eigen::Vector3d& n, double d,
                      double trim, bool exact = true, bool* bounded = nullptr) {
  const std::size_t keep = std::max<std::size_t>(1, static_cast<std::size_t>(trim * subset.size()));
  MirrorImages images = mirrorImages(s, index, subset, n, d, keep, exact);
  if (bounded) *bounded = images.lowerBound;
  std::vector<double>& dist = images.d2;
  std::nth_element(dist.begin(), dist.begin() + static_cast<long>(keep) - 1, dist.end());
  // Summed in ascending order, so the sum does not depend on how the selection arranged them.
  std::sort(dist.begin(), dist.begin() + static_cast<long>(keep));
  double sum = 0.0;
  for (std::size_t k = 0; k < keep; ++k) sum += std::sqrt(dist[k]);
  return sum / static_cast<double>(keep);
}

// Reflective ICP: pairs p ↔ nearest(reflect(p)); the plane that maps the best half of the pairs
// onto each other ([Mitra, Guibas, Pauly 2006] style refinement of a symmetry candidate).
void refineMirror(const SurfaceSample& s, const PointIndex& index, const std::vector<int>& subset,
                  Eigen::Vector3d& n, double& d, const Eigen::Vector3d* keepPerpendicularTo) {
  // The partner of p is the surface point nearest to p's mirror image: the nearest sample moved
  // along its normal onto the image (point-to-plane, so the estimate is not held back by the
  // sample spacing).
  const auto partnerPoint = [&](const Eigen::Vector3d& p, int j) -> Eigen::Vector3d {
    const Eigen::Vector3d q = s.points.row(j);
    if (s.normals.rows() != s.points.rows()) return q;
    const Eigen::Vector3d nq = s.normals.row(j);
    const Eigen::Vector3d image = p - 2.0 * (n.dot(p) - d) * n;
    return image - (image - q).dot(nq) * nq;
  };
  for (int iter = 0; iter < 30; ++iter) {
    const std::size_t keep = subset.size() / 2;
    if (keep < 10) return;
    const MirrorImages images = mirrorImages(s, index, subset, n, d, keep);
    const std::vector<int>& partner = images.partner;
    std::vector<std::pair<double, int>> sorted(subset.size());
    for (std::size_t k = 0; k < subset.size(); ++k) sorted[k] = {images.d2[k], static_cast<int>(k)};
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(keep), sorted.end());
    // The kept pairs in subset order, so the sums below do not depend on the selection's
    // arrangement.
    std::sort(sorted.begin(), sorted.begin() + static_cast<long>(keep),
              [](const auto& a, const auto& b) { return a.second < b.second; });
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < keep; ++k) {
      const int slot = sorted[k].second;
      const Eigen::Vector3d p = s.points.row(subset[static_cast<std::size_t>(slot)]);
      const Eigen::Vector3d q = partnerPoint(p, partner[static_cast<std::size_t>(slot)]);
      const Eigen::Vector3d diff = p - q;
      if (diff.norm() < 20.0) continue;  // pairs near the plane say little about its normal
      m += diff * diff.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
    Eigen::Vector3d nn = eig.eigenvectors().col(2);
    if (keepPerpendicularTo)
      nn = (nn - nn.dot(*keepPerpendicularTo) * *keepPerpendicularTo).normalized();
    if (nn.dot(n) < 0) nn = -nn;
    double sum = 0.0;
    for (std::size_t k = 0; k < keep; ++k) {
      const int slot = sorted[k].second;
      const Eigen::Vector3d p = s.points.row(subset[static_cast<std::size_t>(slot)]);
      const Eigen::Vector3d q = partnerPoint(p, partner[static_cast<std::size_t>(slot)]);
      sum += nn.dot(0.5 * (p + q));
    }
    const double nd = sum / keep;
    const bool converged =
        std::acos(std::clamp(nn.dot(n), -1.0, 1.0)) < 1e-4 && std::abs(nd - d) < 0.01;
    n = nn;
    d = nd;
    if (converged) return;
  }
}

struct MirrorPlane {
  Eigen::Vector3d normal;
  double offset = 0.0;
  double residualMm = 0.0;
};

// Best mirror plane containing the direction `vertical` (searched over its normal's angle and
// offset, then refined).
MirrorPlane findMidSagittal(const SurfaceSample& s, const PointIndex& index,
                            const Eigen::Vector3d& vertical) {
  Eigen::Vector3d e1 = vertical.unitOrthogonal();
  Eigen::Vector3d e2 = vertical.cross(e1);
  // Major horizontal spread: the candidates near it get a mild preference (the body is wider
  // than deep), which only matters when front and back mirror each other almost as well.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d p = s.points.row(i);
    const Eigen::Vector2d q(e1.dot(p), e2.dot(p));
    mean += s.area[static_cast<std::size_t>(i)] * q;
    total += s.area[static_cast<std::size_t>(i)];
  }
  mean /= total;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d p = s.points.row(i);
    const Eigen::Vector2d q = Eigen::Vector2d(e1.dot(p), e2.dot(p)) - mean;
    cov += s.area[static_cast<std::size_t>(i)] * q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig2(cov);
  const Eigen::Vector2d major = eig2.eigenvectors().col(1);
  const Eigen::Vector3d majorDir = (major.x() * e1 + major.y() * e2).normalized();

  std::vector<int> coarse, fine;
  const int step = std::max<int>(1, static_cast<int>(s.size() / 900));
  for (int i = 0; i < s.size(); i += step) coarse.push_back(i);
  const int stepFine = std::max<int>(1, static_cast<int>(s.size() / 4000));
  for (int i = 0; i < s.size(); i += stepFine) fine.push_back(i);

  struct Candidate {
    double score;
    Eigen::Vector3d n;
    double d;
  };
  // 60 normal angles × 7 offsets; each candidate has its own slot, so the order (and the stable
  // sort below) does not depend on the threads.
  // Only the best kRefined are refined, so a candidate whose residual is certainly worse than
  // theirs needs no exact residual: first every score or a lower bound of it (the grid alone),
  // then the exact score of each bounded one that could still be among the best.
  constexpr int kAngles = 60, kOffsets = 7;
  constexpr std::size_t kRefined = 4;
  std::vector<Candidate> candidates(kAngles * kOffsets);
  std::vector<char> bounded(candidates.size(), 0);
  const auto biasOf = [&](const Eigen::Vector3d& n) {
    return 1.0 + 0.3 * std::abs(n.dot(majorDir.cross(vertical).normalized()));
  };
  tbb::parallel_for(0, kAngles, [&](int a) {
    const double theta = a * std::numbers::pi / kAngles;
    const Eigen::Vector3d n = std::cos(theta) * e1 + std::sin(theta) * e2;
    std::vector<double> proj;
    for (int i : coarse) proj.push_back(n.dot(Eigen::Vector3d(s.points.row(i))));
    std::nth_element(proj.begin(), proj.begin() + static_cast<long>(proj.size() / 2), proj.end());
    const double median = proj[proj.size() / 2];
    for (int k = 0; k < kOffsets; ++k) {
      const double d = median + 20.0 * (k - kOffsets / 2);
      const auto slot = static_cast<std::size_t>(a * kOffsets + k);
      bool isBound = false;
      const double r = mirrorResidual(s, index, coarse, n, d, 0.5, false, &isBound);
      bounded[slot] = isBound ? 1 : 0;
      candidates[slot] = {r * biasOf(n), n, d};
    }
  });
  // Branch and bound: in ascending order of score or bound, the bounded ones get their exact
  // score until the next bound exceeds the kRefined-th best exact score (every later candidate
  // is then certainly worse than the kRefined best).
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::ranges::stable_sort(order, {}, [&](std::size_t c) { return candidates[c].score; });
  std::vector<double> bestScores;  // the kRefined best exact scores so far, ascending
  for (std::size_t c : order) {
    if (bestScores.size() == kRefined && candidates[c].score > bestScores.back()) break;
    Candidate& cand = candidates[c];
    if (bounded[c])
      cand.score = mirrorResidual(s, index, coarse, cand.n, cand.d, 0.5) * biasOf(cand.n);
    bestScores.insert(std::ranges::upper_bound(bestScores, cand.score), cand.score);
    if (bestScores.size() > kRefined) bestScores.pop_back();
  }
  // Candidates left bounded keep their bound as score: it is above every refined one's.
  std::ranges::stable_sort(candidates, {}, &Candidate::score);
  MirrorPlane best{Eigen::Vector3d::UnitX(), 0.0, std::numeric_limits<double>::infinity()};
  double bestScore = std::numeric_limits<double>::infinity();
  int tried = 0;
  for (const Candidate& c : candidates) {
    // Refine the few best candidates that are not near-duplicates of one already refined.
    if (tried >= static_cast<int>(kRefined)) break;
    ++tried;
    Eigen::Vector3d n = c.n;
    double d = c.d;
    refineMirror(s, index, fine, n, d, &vertical);
    // Free refinement: the vertical estimate leans a little toward the posed arm; the mirror
    // plane does not.
    refineMirror(s, index, fine, n, d, nullptr);
    const double r = mirrorResidual(s, index, fine, n, d, 0.5);
    const double score = r * (1.0 + 0.3 * std::abs(n.dot(majorDir.cross(vertical).normalized())));
    if (score < bestScore) {
      bestScore = score;
      best = {n, d, r};
    }
  }
  return best;
}

// Point-to-convex-polygon distance (negative inside), mm.
double hullDistance(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  if (hull.size() < 3) return std::numeric_limits<double>::infinity();
  double outside = 0.0, inside = std::numeric_limits<double>::infinity();
  bool isInside = true;
  // Orientation-independent: signed area decides which side is inside.
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  const double orient = area > 0 ? 1.0 : -1.0;
  double minEdge = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = b - a;
    const double cross = orient * (e.x() * (p - a).y() - e.y() * (p - a).x());
    if (cross < 0) isInside = false;
    const double t = std::clamp((p - a).dot(e) / std::max(e.squaredNorm(), 1e-12), 0.0, 1.0);
    minEdge = std::min(minEdge, (a + t * e - p).norm());
  }
  if (isInside) {
    inside = -minEdge;
    return inside;
  }
  outside = minEdge;
  return outside;
}

struct TrunkSlice {
  bool present = false;
  std::vector<Eigen::Vector2d> hull;  // (x, y) of the working frame T
  double areaMm2 = 0.0;
  double widthMm = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

struct Candidate {
  ArmSkeleton skeleton;
  double score = 0.0;
  int upSign = 1, anteriorSign = 1;  // proposals in T
  double abductionRad = 0.0;
  std::string reason;  // why the score is low
};

// Two straight lines through the centre line with a break (the elbow) that fits best.
void fitTwoLines(ArmSkeleton& a) {
  const int n = static_cast<int>(a.centreline.size());
  const auto fit = [&](int from, int to, Eigen::Vector3d& point, Eigen::Vector3d& dir) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = from; i <= to; ++i) mean += a.centreline[static_cast<std::size_t>(i)];
    mean /= (to - from + 1);
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (int i = from; i <= to; ++i) {
      const Eigen::Vector3d d = a.centreline[static_cast<std::size_t>(i)] - mean;
      c += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
    point = mean;
    dir = eig.eigenvectors().col(2);
    if (dir.dot(a.centreline[static_cast<std::size_t>(to)] -
                a.centreline[static_cast<std::size_t>(from)]) < 0)
      dir = -dir;
    return eig.eigenvalues()(0) + eig.eigenvalues()(1);
  };
  double best = std::numeric_limits<double>::infinity();
  int bestK = -1;
  for (int k = 4; k <= n - 5; ++k) {
    Eigen::Vector3d p1, d1, p2, d2;
    const double cost = fit(1, k - 1, p1, d1) + fit(k + 2, n - 2, p2, d2);
    if (cost < best) {
      best = cost;
      bestK = k;
    }
  }
  if (bestK < 0) {
    fit(0, n - 1, a.upperPoint, a.upperDir);
    a.forePoint = a.upperPoint;
    a.foreDir = a.upperDir;
    a.elbow = a.centreline.back();
    a.upperLengthMm = a.lengthMm;
    a.flexionRad = 0.0;
    return;
  }
  fit(1, bestK - 1, a.upperPoint, a.upperDir);
  fit(bestK + 2, n - 2, a.forePoint, a.foreDir);
  // Closest points of the two lines.
  const Eigen::Vector3d w = a.upperPoint - a.forePoint;
  const double b = a.upperDir.dot(a.foreDir), d = a.upperDir.dot(w), e = a.foreDir.dot(w);
  const double den = 1.0 - b * b;
  if (den > 1e-6) {
    const double s = (b * e - d) / den, t = (e - b * d) / den;
    a.elbow = 0.5 * (a.upperPoint + s * a.upperDir + a.forePoint + t * a.foreDir);
  } else {
    a.elbow = a.centreline[static_cast<std::size_t>(bestK)];
  }
  a.upperLengthMm = a.centrelineArc[static_cast<std::size_t>(bestK)];
  a.flexionRad = std::acos(std::clamp(a.upperDir.dot(a.foreDir), -1.0, 1.0));
}

// Geodesic centre line of a limb from its junction with the trunk.
ArmSkeleton skeletonOf(const SurfaceSample& s, const Vertices& pts, const std::vector<int>& members,
                       const std::vector<char>& isJunction, double radius) {
  ArmSkeleton a;
  a.samples = members;
  Vertices local(static_cast<Eigen::Index>(members.size()), 3);
  for (std::size_t k = 0; k < members.size(); ++k)
    local.row(static_cast<Eigen::Index>(k)) = pts.row(members[k]);
  PointIndex index(local);
  std::vector<double> dist(members.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  int roots = 0;
  for (std::size_t k = 0; k < members.size(); ++k)
    if (isJunction[static_cast<std::size_t>(members[k])]) {
      dist[k] = 0.0;
      queue.emplace(0.0, static_cast<int>(k));
      root += local.row(static_cast<Eigen::Index>(k)).transpose();
      ++roots;
    }
  a.root = roots > 0 ? Eigen::Vector3d(root / roots) : Eigen::Vector3d::Zero();
  while (!queue.empty()) {
    const auto [dk, k] = queue.top();
    queue.pop();
    if (dk > dist[static_cast<std::size_t>(k)]) continue;
    const Eigen::Vector3d p = local.row(k);
    for (int j : index.within(p, radius)) {
      const double nd = dk + (Eigen::Vector3d(local.row(j)) - p).norm();
      if (nd < dist[static_cast<std::size_t>(j)]) {
        dist[static_cast<std::size_t>(j)] = nd;
        queue.emplace(nd, j);
      }
    }
  }
  constexpr double bin = 10.0;
  std::vector<Eigen::Vector3d> sum;
  std::vector<double> weight;
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (!std::isfinite(dist[k])) continue;
    const std::size_t b = static_cast<std::size_t>(dist[k] / bin);
    if (b >= sum.size()) {
      sum.resize(b + 1, Eigen::Vector3d::Zero());
      weight.resize(b + 1, 0.0);
    }
    const double w = s.area[static_cast<std::size_t>(members[k])];
    sum[b] += w * local.row(static_cast<Eigen::Index>(k)).transpose();
    weight[b] += w;
    a.areaMm2 += w;
  }
  for (std::size_t b = 0; b < sum.size(); ++b) {
    if (weight[b] < 4.0 * s.spacingMm * s.spacingMm) continue;
    a.centreline.push_back(sum[b] / weight[b]);
    a.centrelineArc.push_back((b + 0.5) * bin);
  }
  a.lengthMm = a.centrelineArc.empty() ? 0.0 : a.centrelineArc.back();
  if (a.centreline.size() >= 10) fitTwoLines(a);
  return a;
}

double band(double v, double lo, double hi, double soft) {
  if (v < lo) return clamp01(1.0 - (lo - v) / soft);
  if (v > hi) return clamp01(1.0 - (v - hi) / soft);
  return 1.0;
}

// How well a limb fits the scan posture ([PM18] §3: 30–40° abduction, ~90° elbow flexion, the
// forearm forward), and the up/anterior signs it implies (in T, where z is the vertical axis and
// y the antero-posterior axis, both of unknown sign).
Candidate judge(ArmSkeleton skeleton, std::optional<Eigen::Vector3d> knownUp,
                std::optional<Eigen::Vector3d> knownAnterior) {
  Candidate c;
  c.skeleton = std::move(skeleton);
  const ArmSkeleton& a = c.skeleton;
  if (a.centreline.size() < 10) {
    c.reason = "too short for an arm";
    return c;
  }
  const Eigen::Vector3d z = knownUp.value_or(Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d y = knownAnterior.value_or(Eigen::Vector3d::UnitY());
  c.upSign = knownUp ? 1 : (a.upperDir.dot(z) < 0 ? 1 : -1);
  c.anteriorSign = knownAnterior ? 1 : (a.foreDir.dot(y) > 0 ? 1 : -1);
  const double downCos = -c.upSign * a.upperDir.dot(z);
  c.abductionRad = std::acos(std::clamp(downCos, -1.0, 1.0));
  const double flexDeg = a.flexionRad / kDeg, abdDeg = c.abductionRad / kDeg;
  const double sFlex = band(flexDeg, 60.0, 120.0, 30.0);
  const double sAbd = band(abdDeg, 15.0, 75.0, 10.0);
  const double sUpper = band(a.upperLengthMm, 150.0, 450.0, 60.0);
  const double sFore = band(a.lengthMm - a.upperLengthMm, 120.0, 650.0, 60.0);
  const double forward = c.anteriorSign * a.foreDir.dot(y);
  const double sForward = band(forward, 0.5, 1.0, 0.4);
  c.score = sFlex * sAbd * sUpper * sFore * sForward;
  c.reason = fmt::format(
      "elbow flexion {:.0f}°, abduction {:.0f}°, upper arm {:.0f} mm, forearm+hand {:.0f} mm, "
      "forearm forward component {:.2f}",
      flexDeg, abdDeg, a.upperLengthMm, a.lengthMm - a.upperLengthMm, forward);
  return c;
}

Eigen::Vector3d row3(const Vertices& v, Eigen::Index i) { return v.row(i).transpose(); }

}  // namespace

// Steps 1–5 with the trunk's axis taken along `vertical` (nullopt: the given frame of `options`)
// and the mid-sagittal plane `knownPlane` (nullptr: searched for).
Result<BodyAnalysis> analyseAlong(const Mesh& scan, const LandmarkOptions& options,
                                  const SurfaceSample& s, const PointIndex& index,
                                  const Eigen::Vector3d& centroid,
                                  std::optional<Eigen::Vector3d> vertical,
                                  const MirrorPlane* knownPlane = nullptr) {
  BodyAnalysis out;
  // Steps 1–2: unsigned axes of T (x lateral, y antero-posterior, z vertical).
  Eigen::Vector3d tx, ty, tz;
  double eigenRatio = 0.0;
  MirrorPlane plane;
  const bool given = !vertical.has_value();
  if (given) {
    const Eigen::Matrix3d r = options.givenFrame->bodyFromScan.linear();
    tx = r.row(0).transpose();
    ty = r.row(1).transpose();
    tz = r.row(2).transpose();
    std::vector<int> all;
    for (int i = 0; i < s.size(); i += std::max<int>(1, static_cast<int>(s.size() / 4000)))
      all.push_back(i);
    const Eigen::Vector3d originScan = options.givenFrame->bodyFromScan.inverse().translation();
    plane = {tx, tx.dot(originScan), mirrorResidual(s, index, all, tx, tx.dot(originScan), 0.5)};
  } else {
    const Eigen::Vector3d axis = *vertical;
    plane = knownPlane ? *knownPlane : findMidSagittal(s, index, axis);
    tx = plane.normal;
    tz = (axis - axis.dot(tx) * tx).normalized();
    ty = tz.cross(tx);
  }
  out.symmetryResidualMm = plane.residualMm;
  const Eigen::Vector3d originScan = centroid - (tx.dot(centroid) - plane.offset) * tx;
  Eigen::Matrix3d tFromScan;
  tFromScan.row(0) = tx.transpose();
  tFromScan.row(1) = ty.transpose();
  tFromScan.row(2) = tz.transpose();
  Vertices pts = (s.points.rowwise() - originScan.transpose()) * tFromScan.transpose();
  Mesh meshT;
  meshT.vertices = (scan.vertices.rowwise() - originScan.transpose()) * tFromScan.transpose();
  meshT.faces = scan.faces;

  // Step 3: trunk sections.
  constexpr double kSliceMm = 10.0;
  const double zMin = pts.col(2).minCoeff(), zMax = pts.col(2).maxCoeff();
  const int slices = static_cast<int>((zMax - zMin) / kSliceMm) + 1;
  std::vector<TrunkSlice> trunk(static_cast<std::size_t>(slices));
  MeshSlicer slicer(meshT, Eigen::Vector3d::UnitZ(), kSliceMm);
  for (int k = 0; k < slices; ++k) {
    const double z = zMin + (k + 0.5) * kSliceMm;
    std::vector<Segment2> segs;
    for (const Segment3& sg : slicer.slice(z)) segs.push_back({sg[0].head<2>(), sg[1].head<2>()});
    const SectionBlobs blobs = sectionBlobs(segs, 2.0, 14.0);
    int best = -1;
    for (int b = 0; b < static_cast<int>(blobs.blobs.size()); ++b) {
      const Blob& bl = blobs.blobs[static_cast<std::size_t>(b)];
      if (bl.box.min().x() > 20.0 || bl.box.max().x() < -20.0) continue;
      if (bl.areaMm2 < 3000.0) continue;
      if (best < 0 || bl.areaMm2 > blobs.blobs[static_cast<std::size_t>(best)].areaMm2) best = b;
    }
    if (best < 0) continue;
    TrunkSlice& t = trunk[static_cast<std::size_t>(k)];
    const Blob& bl = blobs.blobs[static_cast<std::size_t>(best)];
    t.present = true;
    t.hull = bl.hullMm;
    t.areaMm2 = bl.areaMm2;
    t.widthMm = bl.box.sizes().x();
    t.centroid = bl.centroidMm;
  }
  // The trunk is the longest run of present sections through the biggest one.
  int biggest = -1;
  for (int k = 0; k < slices; ++k)
    if (trunk[static_cast<std::size_t>(k)].present &&
        (biggest < 0 || trunk[static_cast<std::size_t>(k)].areaMm2 >
                            trunk[static_cast<std::size_t>(biggest)].areaMm2))
      biggest = k;
  if (biggest < 0)
    return fail(ErrorCode::NotABody,
                "no horizontal section looks like a trunk (nothing crosses the "
                "mid-sagittal plane with the area of a torso)");
  int lo = biggest, hi = biggest;
  while (lo > 0 && trunk[static_cast<std::size_t>(lo - 1)].present) --lo;
  while (hi < slices - 1 && trunk[static_cast<std::size_t>(hi + 1)].present) ++hi;
  for (int k = 0; k < slices; ++k)
    if (k < lo || k > hi) trunk[static_cast<std::size_t>(k)].present = false;
  if ((hi - lo + 1) * kSliceMm < 200.0)
    return fail(ErrorCode::NotABody,
                fmt::format("the trunk found is only {:.0f} mm tall; a torso is at least ~300 mm",
                            (hi - lo + 1) * kSliceMm));

  out.part.assign(static_cast<std::size_t>(s.size()), Part::OtherLimb);
  std::vector<int> trunkIdx, restIdx;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const int k = std::clamp(static_cast<int>((pts(i, 2) - zMin) / kSliceMm), 0, slices - 1);
    bool inTrunk = false;
    for (int kk : {k}) {
      const TrunkSlice& t = trunk[static_cast<std::size_t>(kk)];
      if (t.present && hullDistance(t.hull, pts.row(i).head<2>().transpose()) <= 8.0)
        inTrunk = true;
    }
    if (inTrunk) {
      out.part[static_cast<std::size_t>(i)] = Part::Trunk;
      trunkIdx.push_back(static_cast<int>(i));
    } else {
      restIdx.push_back(static_cast<int>(i));
    }
  }

  // Limbs: connected components of the non-trunk samples.
  const double link = 2.6 * options.sampleSpacingMm;
  Vertices restPts(static_cast<Eigen::Index>(restIdx.size()), 3),
      trunkPts(static_cast<Eigen::Index>(trunkIdx.size()), 3);
  for (std::size_t k = 0; k < restIdx.size(); ++k)
    restPts.row(static_cast<Eigen::Index>(k)) = pts.row(restIdx[k]);
  for (std::size_t k = 0; k < trunkIdx.size(); ++k)
    trunkPts.row(static_cast<Eigen::Index>(k)) = pts.row(trunkIdx[k]);
  PointIndex restIndex(restPts), trunkIndex(trunkPts);
  std::vector<int> parent(restIdx.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto findRoot = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) {
      parent[static_cast<std::size_t>(v)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
      v = parent[static_cast<std::size_t>(v)];
    }
    return v;
  };
  std::vector<char> isJunction(static_cast<std::size_t>(s.size()), 0);
  for (std::size_t k = 0; k < restIdx.size(); ++k) {
    const Eigen::Vector3d p = restPts.row(static_cast<Eigen::Index>(k));
    for (int j : restIndex.within(p, link)) {
      const int a = findRoot(static_cast<int>(k)), b = findRoot(j);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
    const auto [tj, d2] = trunkIndex.nearest(p);
    if (tj >= 0 && d2 <= link * link) isJunction[static_cast<std::size_t>(restIdx[k])] = 1;
  }
  std::map<int, std::vector<int>> components;
  for (std::size_t k = 0; k < restIdx.size(); ++k)
    components[findRoot(static_cast<int>(k))].push_back(restIdx[k]);

  std::optional<Eigen::Vector3d> knownUp, knownAnterior;
  if (given) {
    knownUp = Eigen::Vector3d::UnitZ();
    knownAnterior = Eigen::Vector3d::UnitY();
  }
  std::vector<Candidate> candidates;
  for (const auto& [rootId, members] : components) {
    double area = 0.0;
    int junctions = 0;
    for (int i : members) {
      area += s.area[static_cast<std::size_t>(i)];
      junctions += isJunction[static_cast<std::size_t>(i)];
    }
    if (area < 15000.0 || junctions < 3) continue;
    candidates.push_back(
        judge(skeletonOf(s, pts, members, isJunction, link), knownUp, knownAnterior));
  }
  // Which end of the trunk is narrow like a neck (either end; the sign is decided below).
  const auto neckAt = [&](int dir) {
    double maxWidth = 0.0;
    for (int k = lo; k <= hi; ++k)
      maxWidth = std::max(maxWidth, trunk[static_cast<std::size_t>(k)].widthMm);
    const int end = dir > 0 ? hi : lo;
    return trunk[static_cast<std::size_t>(end)].widthMm < 0.55 * maxWidth;
  };
  if (candidates.empty()) {
    if (neckAt(1) || neckAt(-1))
      return fail(
          ErrorCode::LandmarkNotFound,
          "P2: no axillary fold: no arm stands free of the trunk below the armpit on either "
          "side (is the arm down? the scan posture needs 30–40° abduction)");
    return fail(ErrorCode::NotABody,
                "the shape has a trunk-like core but no limbs and no neck: it is not a human body");
  }

  // Step 4: choose the limb in the scan posture.
  const auto sideOf = [&](const Candidate& c) {
    const Eigen::Vector3d up = c.upSign * (knownUp.value_or(Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d ant = c.anteriorSign * (knownAnterior.value_or(Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d right = ant.cross(up);
    return c.skeleton.root.dot(right) > 0 ? Side::Right : Side::Left;
  };
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates)
    if (!best || c.score > best->score) best = &c;
  if (options.side != SideRequest::Auto) {
    const Side want = options.side == SideRequest::Left ? Side::Left : Side::Right;
    const Candidate* onSide = nullptr;
    for (const Candidate& c : candidates)
      if (sideOf(c) == want && (!onSide || c.score > onSide->score)) onSide = &c;
    if (!onSide || onSide->score < 0.15) {
      if (best && best->score >= 0.15 && sideOf(*best) != want)
        return fail(
            ErrorCode::SideMismatch,
            fmt::format("--side {} was given, but the arm in the scan posture is the {} arm "
                        "({}); use --side {} or auto",
                        sideName(want), sideName(sideOf(*best)), best->reason,
                        sideName(sideOf(*best))));
      return fail(ErrorCode::LandmarkNotFound,
                  fmt::format("P2: no {} arm in the scan posture (30–40° abduction, ~90° elbow "
                              "flexion, forearm forward){}",
                              sideName(want), onSide ? ": " + onSide->reason : ""));
    }
    best = onSide;
  }
  if (best->score < 0.15)
    return fail(ErrorCode::LandmarkNotFound,
                fmt::format("P2: no arm in the scan posture (30–40° abduction, ~90° elbow flexion, "
                            "forearm forward); the best limb has {}",
                            best->reason));

  // Frame in scan coordinates. Without a given frame the vertical is re-estimated from the
  // trunk alone (the arms lean it), kept in the mid-sagittal plane.
  Eigen::Vector3d zT = Eigen::Vector3d::UnitZ(), xT = Eigen::Vector3d::UnitX();
  if (!given) {
    // Mirror plane of the trunk alone (the two arms are posed differently).
    std::vector<int> trunkSubset;
    for (std::size_t k = 0; k < trunkIdx.size();
         k += std::max<std::size_t>(1, trunkIdx.size() / 4000))
      trunkSubset.push_back(static_cast<int>(k));
    PointIndex trunkOnly(trunkPts);
    SurfaceSample trunkSample;
    trunkSample.points = trunkPts;
    trunkSample.normals.resize(trunkPts.rows(), 3);
    for (std::size_t k = 0; k < trunkIdx.size(); ++k)
      trunkSample.normals.row(static_cast<Eigen::Index>(k)) =
          (tFromScan * row3(s.normals, trunkIdx[k])).transpose();
    double d = 0.0;
    refineMirror(trunkSample, trunkOnly, trunkSubset, xT, d, nullptr);
    if (xT.x() < 0) xT = -xT;
    const Eigen::Vector3d e1 = xT.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d e2 = xT.cross(e1).normalized();
    Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
    for (int i : trunkIdx) {
      const Eigen::Vector3d n = tFromScan * row3(s.normals, i);
      const Eigen::Vector2d q(n.dot(e1), n.dot(e2));
      m += s.area[static_cast<std::size_t>(i)] * q * q.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
    const Eigen::Vector2d v = eig.eigenvectors().col(0);
    zT = (v.x() * e1 + v.y() * e2).normalized();
    if (zT.z() < 0) zT = -zT;
  }
  if (!given) {
    // The vertical cue: how little the trunk's normals vary along the vertical found, relative
    // to the next direction (the trunk alone is the tube; λ0/λ1 when zT is its axis).
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (int i : trunkIdx) {
      const Eigen::Vector3d n = tFromScan * row3(s.normals, i);
      m += s.area[static_cast<std::size_t>(i)] * n * n.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
    eigenRatio = zT.dot(m * zT) / std::max(eig.eigenvalues()(1), 1e-12);
  }
  out.postureScore = best->score;
  const Eigen::Vector3d upT = best->upSign * zT;
  const Eigen::Vector3d antT = best->anteriorSign * zT.cross(xT).normalized();
  const Eigen::Matrix3d scanFromT = tFromScan.transpose();
  out.up = scanFromT * upT;
  out.anterior = scanFromT * antT;
  out.right = out.anterior.cross(out.up);
  out.side = sideOf(*best);
  out.originMm = originScan;
  out.arm = best->skeleton;
  const auto toScan = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return scanFromT * p + originScan;
  };
  out.arm.root = toScan(out.arm.root);
  out.arm.elbow = toScan(out.arm.elbow);
  out.arm.upperPoint = toScan(out.arm.upperPoint);
  out.arm.forePoint = toScan(out.arm.forePoint);
  out.arm.upperDir = scanFromT * out.arm.upperDir;
  out.arm.foreDir = scanFromT * out.arm.foreDir;
  for (auto& p : out.arm.centreline) p = toScan(p);
  for (int i : out.arm.samples) out.part[static_cast<std::size_t>(i)] = Part::Arm;
  const double upSign = best->upSign;
  out.trunkTopMm = upSign > 0 ? zMin + (hi + 1) * kSliceMm : -(zMin + lo * kSliceMm);
  out.trunkBottomMm = upSign > 0 ? zMin + lo * kSliceMm : -(zMin + (hi + 1) * kSliceMm);
  out.hasNeck = neckAt(best->upSign);

  // Confidence: each factor is 1 when its cue is unambiguous.
  double second = 0.0;
  for (const Candidate& c : candidates)
    if (&c != best && sideOf(c) != out.side) second = std::max(second, c.score);
  const double cVertical = given ? 1.0 : clamp01((1.0 - eigenRatio) / 0.4);
  const double cSymmetry = given ? 1.0 : clamp01(1.0 - (plane.residualMm - 6.0) / 20.0);
  const double cPosture = clamp01(best->score);
  const double cSide =
      options.side != SideRequest::Auto ? 1.0 : clamp01(0.5 + (best->score - second));
  out.confidence = cVertical * cSymmetry * cPosture * cSide;
  out.notes.push_back(fmt::format("vertical: trunk normal-variance ratio {:.2f} (factor {:.2f})",
                                  eigenRatio, cVertical));
  out.notes.push_back(fmt::format("mid-sagittal mirror residual {:.1f} mm (factor {:.2f})",
                                  plane.residualMm, cSymmetry));
  out.notes.push_back(fmt::format("scanned arm: {} (factor {:.2f})", best->reason, cPosture));
  out.notes.push_back(fmt::format("side {}: other side's posture score {:.2f} (factor {:.2f})",
                                  sideName(out.side), second, cSide));
  return out;
}

Result<BodyAnalysis> analyseBody(const Mesh& scan, const LandmarkOptions& options) {
  if (scan.faceCount() < 100)
    return fail(
        ErrorCode::NotABody,
        fmt::format("the scan has {} triangles; a body scan has thousands", scan.faceCount()));
  const Eigen::AlignedBox3d box = boundingBox(scan.vertices);
  if (box.sizes().maxCoeff() < 250.0)
    return fail(ErrorCode::NotABody,
                fmt::format("the scan is {:.0f} mm across at most; a torso with an arm is at least "
                            "~400 mm (wrong --units?)",
                            box.sizes().maxCoeff()));
  SurfaceSample s = sampleSurface(scan, options.sampleSpacingMm);
  if (s.size() < 500)
    return fail(ErrorCode::NotABody, "the scan has too little surface to be a body");
  PointIndex index(s.points);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    centroid += s.area[static_cast<std::size_t>(i)] * row3(s.points, i);
    total += s.area[static_cast<std::size_t>(i)];
  }
  centroid /= total;

  const auto withSample = [&](Result<BodyAnalysis> r) -> Result<BodyAnalysis> {
    if (r) r->sample = std::move(s);
    return r;
  };
  if (options.givenFrame) return withSample(analyseAlong(scan, options, s, index, centroid, {}));

  // Step 1 again, on the trunk alone: the whole scan's normals hold the arm's too, and a forearm
  // scanned all round (with the hand) tilts their least-variance direction in the coronal plane
  // (9.8° on a simulated male_p50 whose forearm was scanned whole, against 1.8° when its distal
  // half was missing), which moves the coronal construction and the GH centre by centimetres.
  // The trunk's samples of the first analysis give the vertical once more, and the analysis is
  // repeated along it; the refined one is kept when it finds the arm in the posture as well.
  constexpr double kTrunkTubeRatio = 0.7;  // the trunk alone must look like a tube
  // Only a clear disagreement is corrected: re-analysing after small turns (0.5–3°) cost the GH
  // centre 1.7 mm at the median on 23 virtual subjects scanned without the forearm whole.
  constexpr double kMinTurnDeg = 3.0;
  const auto refinedOnTrunk = [&](Result<BodyAnalysis> r) -> Result<BodyAnalysis> {
    if (!r) return r;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> trunkEig(normalScatter(
        s, [&](Eigen::Index i) { return r->part[static_cast<std::size_t>(i)] == Part::Trunk; }));
    const double trunkRatio =
        trunkEig.eigenvalues()(0) / std::max(trunkEig.eigenvalues()(1), 1e-12);
    const Eigen::Vector3d v = trunkEig.eigenvectors().col(0);
    const double turn = std::acos(std::min(1.0, std::abs(v.dot(r->up)))) * 180.0 / std::numbers::pi;
    if (trunkRatio > kTrunkTubeRatio || turn < kMinTurnDeg || turn > 20.0) return r;
    Result<BodyAnalysis> again = analyseAlong(scan, options, s, index, centroid, v);
    if (!again || again->postureScore < std::min(0.5, r->postureScore)) return r;
    again->notes.push_back(fmt::format(
        "vertical refined on the trunk's surface alone: turned {:.1f}° from the whole scan's",
        turn));
    return again;
  };

  // Step 1: the vertical is the direction of least normal variance of an upright trunk. A torso
  // cropped short (no head, no belly) is not much longer than it is wide, and the posed arm's
  // normals add to the count, so that direction can be another body axis: the other two
  // principal directions are tried too, and the one under which an arm in the scan posture is
  // found with the highest frame confidence wins.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
      normalScatter(s, [](Eigen::Index) { return true; }));
  const double ratio = eig.eigenvalues()(0) / std::max(eig.eigenvalues()(1), 1e-12);
  // An upright trunk's normals lie mostly horizontal; normals spread evenly over all directions
  // (a ball, a blob) leave no vertical to find.
  if (ratio > 0.9)
    return fail(ErrorCode::NotABody,
                fmt::format("the surface has no long axis (its normals point evenly in every "
                            "direction, variance ratio {:.2f}): not a torso with an arm",
                            ratio));
  Result<BodyAnalysis> first =
      analyseAlong(scan, options, s, index, centroid, Eigen::Vector3d(eig.eigenvectors().col(0)));
  // Under a tube-like first guess (whole trunks: λ0/λ1 0.37–0.40) its answer stands, success or
  // failure: a wrong vertical can show a limb that looks posed (a body with the arm down would
  // then pass). Only a scan whose normals do not give the vertical clearly (a torso cropped
  // short: 0.70 on samples/subject_c) is tried under other verticals.
  constexpr double kTubeRatio = 0.55;
  if (ratio < kTubeRatio) return withSample(refinedOnTrunk(std::move(first)));
  if (first && first->postureScore >= 0.5 && first->confidence >= 0.3)
    return withSample(refinedOnTrunk(std::move(first)));
  std::optional<Result<BodyAnalysis>> best;
  if (first) best = std::move(first);
  for (int k = 1; k < 3; ++k) {
    Result<BodyAnalysis> r =
        analyseAlong(scan, options, s, index, centroid, Eigen::Vector3d(eig.eigenvectors().col(k)));
    if (!r) continue;
    if (!best || !*best || r->confidence > (*best)->confidence) best = std::move(r);
  }
  if (!best || !*best || (*best)->postureScore < 0.5) {
    // Still no clear arm: the body's vertical lies in the mid-sagittal plane, but a torso that is
    // neither long nor symmetric front to back need not have it along a principal direction.
    // The plane is found once and the vertical swept through it every 15°.
    const MirrorPlane plane = findMidSagittal(s, index, eig.eigenvectors().col(0));
    const Eigen::Vector3d e1 = plane.normal.unitOrthogonal(), e2 = plane.normal.cross(e1);
    for (int k = 0; k < 12; ++k) {
      const double theta = k * std::numbers::pi / 12.0;
      Result<BodyAnalysis> r =
          analyseAlong(scan, options, s, index, centroid,
                       Eigen::Vector3d(std::cos(theta) * e1 + std::sin(theta) * e2), &plane);
      if (!r) continue;
      const bool clear = r->postureScore >= 0.5 && r->confidence >= 0.3;
      if (!best || !*best || r->confidence > (*best)->confidence) best = std::move(r);
      if (clear) break;
    }
  }
  if (best && *best) {
    (*best)->notes.push_back(
        "vertical: the direction of least normal variance of the whole scan gave no clear arm "
        "in the scan posture; of the other principal directions and the directions swept "
        "through the mid-sagittal plane, the one with the highest frame confidence was taken");
    return withSample(refinedOnTrunk(std::move(*best)));
  }
  return first;  // every axis failed: the error of the most likely one
}

namespace {

constexpr std::string_view kBodyMagic = "exofit body analysis 1\n";

// FNV-1a over the sample's numbers: the same scan and spacing give the same sample, so this only
// tells a sample made otherwise (another scan, another sampling) from the one kept.
std::uint64_t sampleChecksum(const SurfaceSample& s) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  mix(s.points.data(), std::size_t(s.points.size()) * sizeof(double));
  mix(s.normals.data(), std::size_t(s.normals.size()) * sizeof(double));
  mix(s.area.data(), s.area.size() * sizeof(double));
  mix(&s.spacingMm, sizeof(double));
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put(const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); }
  void put(const std::string& text) {
    put(std::uint64_t(text.size()));
    bytes += text;
  }
  template <class T>
  void putAll(const std::vector<T>& values) {
    put(std::uint64_t(values.size()));
    for (const T& v : values) put(v);
  }
  std::string bytes;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : rest_(bytes) {}
  template <class T>
  bool get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (rest_.size() < sizeof(T)) return false;
    std::memcpy(&v, rest_.data(), sizeof(T));
    rest_.remove_prefix(sizeof(T));
    return true;
  }
  bool get(Eigen::Vector3d& v) { return get(v.x()) && get(v.y()) && get(v.z()); }
  bool get(std::string& text) {
    std::uint64_t n = 0;
    if (!get(n) || rest_.size() < n) return false;
    text.assign(rest_.data(), std::size_t(n));
    rest_.remove_prefix(std::size_t(n));
    return true;
  }
  template <class T>
  bool getAll(std::vector<T>& values) {
    std::uint64_t n = 0;
    if (!get(n) || n > rest_.size()) return false;  // every value takes at least a byte
    values.resize(std::size_t(n));
    for (T& v : values)
      if (!get(v)) return false;
    return true;
  }
  bool done() const { return rest_.empty(); }

 private:
  std::string_view rest_;
};

}  // namespace

// A field added to either struct must be added to the encoding below (and kBodyMagic's version
// raised), or a frame read back would lack it: the sizes (x86-64, libstdc++) tell.
static_assert(sizeof(BodyAnalysis) == 512 && sizeof(ArmSkeleton) == 248,
              "BodyAnalysis or ArmSkeleton changed: update encodeBodyAnalysis/decodeBodyAnalysis");

std::string encodeBodyAnalysis(const BodyAnalysis& b) {
  Writer w;
  w.bytes = kBodyMagic;
  w.put(sampleChecksum(b.sample));
  w.putAll(b.part);
  w.put(b.up), w.put(b.anterior), w.put(b.right), w.put(b.originMm);
  w.put(std::int32_t(b.side));
  w.put(b.confidence), w.put(b.postureScore);
  w.putAll(b.notes);
  const ArmSkeleton& a = b.arm;
  w.putAll(a.samples);
  w.putAll(a.centreline);
  w.putAll(a.centrelineArc);
  w.put(a.root), w.put(a.upperDir), w.put(a.upperPoint), w.put(a.foreDir), w.put(a.forePoint),
      w.put(a.elbow);
  w.put(a.upperLengthMm), w.put(a.lengthMm), w.put(a.flexionRad), w.put(a.areaMm2);
  w.put(b.symmetryResidualMm), w.put(b.trunkTopMm), w.put(b.trunkBottomMm);
  w.put(std::uint8_t(b.hasNeck));
  return std::move(w.bytes);
}

std::optional<BodyAnalysis> decodeBodyAnalysis(std::string_view bytes, const Mesh& scanMm,
                                               const LandmarkOptions& options) {
  if (!bytes.starts_with(kBodyMagic)) return std::nullopt;
  Reader r(bytes.substr(kBodyMagic.size()));
  BodyAnalysis b;
  std::uint64_t checksum = 0;
  std::int32_t side = 0;
  std::uint8_t hasNeck = 0;
  ArmSkeleton& a = b.arm;
  const bool whole =
      r.get(checksum) && r.getAll(b.part) && r.get(b.up) && r.get(b.anterior) && r.get(b.right) &&
      r.get(b.originMm) && r.get(side) && r.get(b.confidence) && r.get(b.postureScore) &&
      r.getAll(b.notes) && r.getAll(a.samples) && r.getAll(a.centreline) &&
      r.getAll(a.centrelineArc) && r.get(a.root) && r.get(a.upperDir) && r.get(a.upperPoint) &&
      r.get(a.foreDir) && r.get(a.forePoint) && r.get(a.elbow) && r.get(a.upperLengthMm) &&
      r.get(a.lengthMm) && r.get(a.flexionRad) && r.get(a.areaMm2) && r.get(b.symmetryResidualMm) &&
      r.get(b.trunkTopMm) && r.get(b.trunkBottomMm) && r.get(hasNeck) && r.done();
  if (!whole || (side != std::int32_t(Side::Right) && side != std::int32_t(Side::Left)) ||
      hasNeck > 1)
    return std::nullopt;
  b.side = static_cast<Side>(side);
  b.hasNeck = hasNeck == 1;
  b.sample = sampleSurface(scanMm, options.sampleSpacingMm);
  if (sampleChecksum(b.sample) != checksum || b.part.size() != std::size_t(b.sample.size()))
    return std::nullopt;
  for (Part p : b.part)
    if (p != Part::Trunk && p != Part::Arm && p != Part::OtherLimb) return std::nullopt;
  for (int k : a.samples)
    if (k < 0 || k >= b.sample.size()) return std::nullopt;
  return b;
}

}  // namespace exofit::landmarks::detail
