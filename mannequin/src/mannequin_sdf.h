// SPDX-License-Identifier: GPL-3.0-or-later
// Signed distance fields of anatomical primitives and their smooth blends: the implicit
// surface the mannequin is meshed from. Negative inside, mm. Primitives after Quilez,
// "distance functions" (iquilezles.org/articles/distfunctions); the ellipsoid, the lofted
// sections and the blends are approximations that are exact on the surface.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace exofit::mannequin::detail {

using Vec3 = Eigen::Vector3d;

// Where a primitive sits: local = localFromWorld · (world − origin). localFromWorld is
// orthogonal; a mirrored primitive has an improper one (det −1).
struct Placement {
  Vec3 origin = Vec3::Zero();
  Eigen::Matrix3d localFromWorld = Eigen::Matrix3d::Identity();

  Vec3 toLocal(const Vec3& world) const { return localFromWorld * (world - origin); }
  // The placement with local axes given as world columns (a rotation) at `originMm`.
  static Placement fromAxes(const Vec3& originMm, const Eigen::Matrix3d& axesInWorld);
};

// A smooth monotone profile v(s): piecewise cubic Hermite through knots with Fritsch–Carlson
// slopes (no overshoot), constant beyond the end knots.
class Profile {
 public:
  Profile() = default;
  Profile(std::vector<double> s, std::vector<double> v);  // s strictly increasing, ≥ 2 knots
  double at(double s) const;
  double slopeAt(double s) const;            // dv/ds
  double at(double s, double& slope) const;  // value and dv/ds in one lookup
  bool empty() const { return s_.empty(); }
  Profile scaled(double factor) const;
  void scale(double factor);

 private:
  std::vector<double> s_, v_, m_;
};

// A generalised cylinder along local +z from s0 to s1: at height s the cross-section is a
// superellipse with half-extents xPos/xNeg along local ±x and yPos/yNeg along ±y and exponent
// `exponent` (2 = ellipse; `exponentNeg` on the −y half when set), the ends rounded with radius
// `endRounding`.
struct Loft {
  double s0 = 0.0, s1 = 1.0;
  Profile xPos, xNeg, yPos, yNeg, exponent, exponentNeg;
  double endRounding = 5.0;

  // The skin's local y on the +y (front) or −y (back) side at local (x, s).
  double surfaceY(double x, double s, bool positive) const;
};

// Tube: the union of capsules of radius ra along the polyline `points` (a bump along it has no
// seams at the joints, unlike a chain of round cones).
enum class Shape { Ellipsoid, RoundCone, RoundBox, Loft, HalfSpace, Tube };

struct Primitive {
  Shape shape = Shape::Ellipsoid;
  Placement placement;       // Ellipsoid, RoundBox, Loft, HalfSpace (outside along local +z)
  Vec3 size = Vec3::Ones();  // ellipsoid radii, round-box half extents (mm)
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // round cone end centres, world mm
  double ra = 1.0, rb = 1.0;                // round cone end radii / round-box edge radius (ra)
  Loft loft;
  std::vector<Vec3> points;  // Tube polyline, world mm

  double evaluate(const Vec3& worldMm) const;
  // A sphere that contains the primitive (mm); HalfSpace has none (radius +inf).
  Vec3 boundCentre() const;
  double boundRadius() const;
  // The same primitive mirrored through the plane x = 0.
  Primitive mirroredX() const;
  // Bump weight in [0, 1]: 1 on the core, 0 on and outside the support (Ellipsoid, RoundCone).
  double bumpWeight(const Vec3& worldMm) const;
};

Primitive ellipsoid(const Vec3& centreMm, const Eigen::Matrix3d& axes, const Vec3& radiiMm);
Primitive roundCone(const Vec3& aMm, double raMm, const Vec3& bMm, double rbMm);
Primitive roundBox(const Vec3& centreMm, const Eigen::Matrix3d& axes, const Vec3& halfMm,
                   double edgeRadiusMm);
Primitive loft(const Vec3& originMm, const Eigen::Matrix3d& axes, Loft shape);
Primitive halfSpace(const Vec3& pointMm, const Vec3& outwardNormal);
Primitive tube(std::vector<Vec3> pointsMm, double radiusMm);

// How a node combines with everything before it. Bump raises the surface by
// radiusMm · (1 − smootherstep(t)) inside the primitive's support, t the normalised radius
// (ellipsoid: |local/radii|, round cone and tube: distance to the axis / radius): a smooth muscle
// or bone prominence without the creases a union of a thin solid leaves.
enum class Blend { Union, Subtract, Intersect, Bump };

struct Node {
  Primitive primitive;
  Blend blend = Blend::Union;
  double radiusMm = 0.0;  // blend radius k of the smooth min/max (0 = sharp); Bump: height, mm
  std::string name;       // anatomical name, for debugging
};

// Polynomial smooth minimum (Quilez): min(a, b) − k·h²/4, h = max(k − |a − b|, 0)/k. Equals
// min(a, b) exactly when |a − b| ≥ k, which lets far nodes be skipped without changing a value.
inline double smoothMin(double a, double b, double k) {
  if (k <= 0.0) return a < b ? a : b;
  const double d = a - b;
  const double h = (k - (d < 0 ? -d : d)) / k;
  const double m = a < b ? a : b;
  return h > 0.0 ? m - 0.25 * k * h * h : m;
}
inline double smoothMax(double a, double b, double k) { return -smoothMin(-a, -b, k); }

// An ordered list of nodes: f = node_n ∘ … ∘ node_1 applied to +∞.
class ImplicitBody {
 public:
  void add(Node node) { nodes_.push_back(std::move(node)); }
  void append(const ImplicitBody& other);
  const std::vector<Node>& nodes() const { return nodes_; }
  ImplicitBody mirroredX() const;

  double evaluate(const Vec3& p) const;
  // The same, over the nodes listed in `subset` (indices, ascending).
  double evaluate(const Vec3& p, const std::vector<int>& subset) const;
  // The nodes of `candidates` that may change f anywhere within `radiusMm` of `centreMm` where
  // |f| < bandMm: the others contribute exactly nothing there (see smoothMin).
  void relevantNodes(const Vec3& centreMm, double radiusMm, double bandMm,
                     const std::vector<int>& candidates, std::vector<int>& out) const;
  // Bounds of the union nodes' bounding spheres clipped by the half-space nodes' planes when
  // they are axis-aligned.
  Eigen::AlignedBox3d bounds() const;
  double largestUnionRadius() const;

 private:
  std::vector<Node> nodes_;
};

// The Lipschitz bound used for culling: the approximate fields change by at most this many mm
// per mm of distance.
inline constexpr double kLipschitzBound = 2.0;

}  // namespace exofit::mannequin::detail
