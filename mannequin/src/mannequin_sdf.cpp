// SPDX-License-Identifier: GPL-3.0-or-later
#include "mannequin_sdf.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace exofit::mannequin::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Eigen::Matrix3d kMirror = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();

// Quilez's ellipsoid bound k0·(k0 − 1)/k1: exact on the surface, close to the distance near it.
double ellipsoidField(const Vec3& p, const Vec3& r) {
  const double k0 = p.cwiseQuotient(r).norm();
  const double k1 = p.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-12) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

// Quilez's exact round cone between spheres (a, ra) and (b, rb).
double roundConeField(const Vec3& p, const Vec3& a, double ra, const Vec3& b, double rb) {
  const Vec3 ba = b - a;
  const double l2 = ba.squaredNorm();
  const double rr = ra - rb;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vec3 pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : rr < 0 ? -1.0 : 0.0) * rr * rr * x2;
  if ((z > 0 ? 1.0 : z < 0 ? -1.0 : 0.0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
  if ((y > 0 ? 1.0 : y < 0 ? -1.0 : 0.0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
}

double roundBoxField(const Vec3& p, const Vec3& half, double radius) {
  const Vec3 q = p.cwiseAbs() - (half - Vec3::Constant(radius));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - radius;
}

// Distance-like value of the superellipse |x/rx|^n + |y/ry|^n = 1, first order: (r − 1)/|∇r|
// with r = (|x/rx|^n + |y/ry|^n)^(1/n). The ellipse (n = 2) avoids the transcendental calls.
double superellipseField(double x, double y, double rx, double ry, double n) {
  const double ax = std::abs(x) / rx, ay = std::abs(y) / ry;
  if (std::abs(n - 2.0) < 1e-9) {
    const double r = std::sqrt(ax * ax + ay * ay);
    if (r < 1e-9) return -std::min(rx, ry);
    const double gx = ax / rx, gy = ay / ry;
    return (r - 1.0) * r / std::sqrt(gx * gx + gy * gy);
  }
  // a^n = exp(n ln a); ∂r/∂a = a^(n−1) r^(1−n) = (a^n / a) · r / Σ.
  const double px = ax > 1e-12 ? std::exp(n * std::log(ax)) : 0.0;
  const double py = ay > 1e-12 ? std::exp(n * std::log(ay)) : 0.0;
  const double sum = px + py;
  if (sum < 1e-18) return -std::min(rx, ry);
  const double r = std::exp(std::log(sum) / n);
  const double gx = ax > 1e-12 ? px / ax / rx : 0.0;
  const double gy = ay > 1e-12 ? py / ay / ry : 0.0;
  const double g = std::sqrt(gx * gx + gy * gy) * r / sum;
  return (r - 1.0) / g;
}

double loftField(const Vec3& p, const Loft& l) {
  const double s = std::clamp(p.z(), l.s0, l.s1);
  double sx = 0.0, sy = 0.0;
  const double rx = p.x() >= 0 ? l.xPos.at(s, sx) : l.xNeg.at(s, sx);
  const double ry = p.y() >= 0 ? l.yPos.at(s, sy) : l.yNeg.at(s, sy);
  const double n = p.y() < 0 && !l.exponentNeg.empty() ? l.exponentNeg.at(s) : l.exponent.at(s);
  const double e = l.endRounding;
  double d2 = superellipseField(p.x(), p.y(), rx, ry, n);
  // Tilt of the wall: the distance to a wall whose radius changes by r' per mm along the axis
  // is the radial gap times cos(atan r'). The slope is weighted by where the point lies.
  const double wx = std::abs(p.x()) / rx, wy = std::abs(p.y()) / ry;
  const double wsum = wx * wx + wy * wy;
  const double slope = wsum > 1e-12 ? (wx * wx * sx + wy * wy * sy) / wsum : 0.0;
  d2 /= std::sqrt(1.0 + slope * slope);
  // Extrusion with rounded end edges.
  const double dz = std::max(l.s0 - p.z(), p.z() - l.s1);
  const double u = d2 + e, v = dz + e;
  const double pu = std::max(u, 0.0), pv = std::max(v, 0.0);
  return std::min(std::max(u, v), 0.0) + std::sqrt(pu * pu + pv * pv) - e;
}

// Distance from p to the polyline.
double polylineDistance(const Vec3& p, const std::vector<Vec3>& pts) {
  double best = INFINITY;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec3 ba = pts[i + 1] - pts[i];
    const double h = std::clamp((p - pts[i]).dot(ba) / ba.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - pts[i] - h * ba).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace

double Loft::surfaceY(double x, double s, bool positive) const {
  const double rx = x >= 0 ? xPos.at(s) : xNeg.at(s);
  const double ry = positive ? yPos.at(s) : yNeg.at(s);
  const double n = !positive && !exponentNeg.empty() ? exponentNeg.at(s) : exponent.at(s);
  const double ax = std::min(std::abs(x) / rx, 1.0);
  const double y = ry * std::pow(1.0 - std::pow(ax, n), 1.0 / n);
  return positive ? y : -y;
}

Placement Placement::fromAxes(const Vec3& originMm, const Eigen::Matrix3d& axesInWorld) {
  return Placement{originMm, axesInWorld.transpose()};
}

Profile::Profile(std::vector<double> s, std::vector<double> v)
    : s_(std::move(s)), v_(std::move(v)), m_(s_.size(), 0.0) {
  assert(s_.size() == v_.size() && s_.size() >= 2);
  const size_t n = s_.size();
  std::vector<double> delta(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) delta[i] = (v_[i + 1] - v_[i]) / (s_[i + 1] - s_[i]);
  m_[0] = delta[0];
  m_[n - 1] = delta[n - 2];
  for (size_t i = 1; i + 1 < n; ++i)
    m_[i] = delta[i - 1] * delta[i] <= 0 ? 0.0 : 0.5 * (delta[i - 1] + delta[i]);
  // Fritsch–Carlson limiter keeps each piece monotone.
  for (size_t i = 0; i + 1 < n; ++i) {
    if (delta[i] == 0.0) {
      m_[i] = m_[i + 1] = 0.0;
      continue;
    }
    const double a = m_[i] / delta[i], b = m_[i + 1] / delta[i];
    const double h = a * a + b * b;
    if (h > 9.0) {
      const double t = 3.0 / std::sqrt(h);
      m_[i] = t * a * delta[i];
      m_[i + 1] = t * b * delta[i];
    }
  }
}

double Profile::at(double s) const {
  if (s <= s_.front()) return v_.front();
  if (s >= s_.back()) return v_.back();
  const size_t i = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
  const double h = s_[i + 1] - s_[i];
  const double t = (s - s_[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * v_[i] + (t3 - 2 * t2 + t) * h * m_[i] +
         (-2 * t3 + 3 * t2) * v_[i + 1] + (t3 - t2) * h * m_[i + 1];
}

double Profile::at(double s, double& slope) const {
  if (s <= s_.front() || s >= s_.back()) {
    slope = 0.0;
    return s <= s_.front() ? v_.front() : v_.back();
  }
  const size_t i = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
  const double h = s_[i + 1] - s_[i];
  const double t = (s - s_[i]) / h;
  const double t2 = t * t, t3 = t2 * t;
  slope = ((6 * t2 - 6 * t) * v_[i] + (-6 * t2 + 6 * t) * v_[i + 1]) / h +
          (3 * t2 - 4 * t + 1) * m_[i] + (3 * t2 - 2 * t) * m_[i + 1];
  return (2 * t3 - 3 * t2 + 1) * v_[i] + (t3 - 2 * t2 + t) * h * m_[i] +
         (-2 * t3 + 3 * t2) * v_[i + 1] + (t3 - t2) * h * m_[i + 1];
}

double Profile::slopeAt(double s) const {
  if (s <= s_.front() || s >= s_.back()) return 0.0;
  const size_t i = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
  const double h = s_[i + 1] - s_[i];
  const double t = (s - s_[i]) / h;
  const double t2 = t * t;
  return ((6 * t2 - 6 * t) * v_[i] + (-6 * t2 + 6 * t) * v_[i + 1]) / h +
         (3 * t2 - 4 * t + 1) * m_[i] + (3 * t2 - 2 * t) * m_[i + 1];
}

Profile Profile::scaled(double factor) const {
  Profile p = *this;
  p.scale(factor);
  return p;
}

void Profile::scale(double factor) {
  for (double& v : v_) v *= factor;
  for (double& m : m_) m *= factor;
}

double Primitive::evaluate(const Vec3& w) const {
  switch (shape) {
    case Shape::Ellipsoid:
      return ellipsoidField(placement.toLocal(w), size);
    case Shape::RoundCone:
      return roundConeField(w, a, ra, b, rb);
    case Shape::RoundBox:
      return roundBoxField(placement.toLocal(w), size, ra);
    case Shape::Loft:
      return loftField(placement.toLocal(w), loft);
    case Shape::HalfSpace:
      return placement.toLocal(w).z();
    case Shape::Tube:
      return polylineDistance(w, points) - ra;
  }
  return kInf;
}

Vec3 Primitive::boundCentre() const {
  switch (shape) {
    case Shape::RoundCone:
      return 0.5 * (a + b);
    case Shape::Tube: {
      Eigen::AlignedBox3d box;
      for (const Vec3& p : points) box.extend(p);
      return box.center();
    }
    case Shape::Loft:
      return placement.origin +
             placement.localFromWorld.transpose() * Vec3(0, 0, 0.5 * (loft.s0 + loft.s1));
    default:
      return placement.origin;
  }
}

double Primitive::boundRadius() const {
  switch (shape) {
    case Shape::Ellipsoid:
      return size.maxCoeff();
    case Shape::RoundCone:
      return 0.5 * (b - a).norm() + std::max(ra, rb);
    case Shape::RoundBox:
      return size.norm();
    case Shape::Loft: {
      double r = 0.0;
      const int samples = 32;
      for (int i = 0; i <= samples; ++i) {
        const double s = loft.s0 + (loft.s1 - loft.s0) * i / samples;
        r = std::max({r, loft.xPos.at(s), loft.xNeg.at(s), loft.yPos.at(s), loft.yNeg.at(s)});
      }
      return std::hypot(0.5 * (loft.s1 - loft.s0), r * std::sqrt(2.0));
    }
    case Shape::HalfSpace:
      return kInf;
    case Shape::Tube: {
      const Vec3 c = boundCentre();
      double r = 0.0;
      for (const Vec3& p : points) r = std::max(r, (p - c).norm());
      return r + ra;
    }
  }
  return kInf;
}

double Primitive::bumpWeight(const Vec3& w) const {
  double t = 1.0;
  if (shape == Shape::Ellipsoid) {
    t = placement.toLocal(w).cwiseQuotient(size).norm();
  } else if (shape == Shape::Tube) {
    t = polylineDistance(w, points) / ra;
  } else if (shape == Shape::RoundCone) {
    const Vec3 ba = b - a;
    const double h = std::clamp((w - a).dot(ba) / ba.squaredNorm(), 0.0, 1.0);
    t = (w - a - h * ba).norm() / (ra + h * (rb - ra));
  }
  if (t >= 1.0) return 0.0;
  // 1 − smootherstep(t): flat at the core and at the rim.
  return 1.0 - t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}

Primitive Primitive::mirroredX() const {
  Primitive m = *this;
  m.placement.origin = kMirror * placement.origin;
  m.placement.localFromWorld = placement.localFromWorld * kMirror;
  m.a = kMirror * a;
  m.b = kMirror * b;
  for (Vec3& p : m.points) p = kMirror * p;
  return m;
}

Primitive ellipsoid(const Vec3& centreMm, const Eigen::Matrix3d& axes, const Vec3& radiiMm) {
  Primitive p;
  p.shape = Shape::Ellipsoid;
  p.placement = Placement::fromAxes(centreMm, axes);
  p.size = radiiMm;
  return p;
}

Primitive roundCone(const Vec3& aMm, double raMm, const Vec3& bMm, double rbMm) {
  Primitive p;
  p.shape = Shape::RoundCone;
  p.a = aMm;
  p.b = bMm;
  p.ra = raMm;
  p.rb = rbMm;
  assert((bMm - aMm).norm() > std::abs(raMm - rbMm));
  return p;
}

Primitive roundBox(const Vec3& centreMm, const Eigen::Matrix3d& axes, const Vec3& halfMm,
                   double edgeRadiusMm) {
  Primitive p;
  p.shape = Shape::RoundBox;
  p.placement = Placement::fromAxes(centreMm, axes);
  p.size = halfMm;
  p.ra = edgeRadiusMm;
  return p;
}

Primitive loft(const Vec3& originMm, const Eigen::Matrix3d& axes, Loft shape) {
  Primitive p;
  p.shape = Shape::Loft;
  p.placement = Placement::fromAxes(originMm, axes);
  p.loft = std::move(shape);
  return p;
}

Primitive tube(std::vector<Vec3> pointsMm, double radiusMm) {
  assert(pointsMm.size() >= 2);
  Primitive p;
  p.shape = Shape::Tube;
  p.points = std::move(pointsMm);
  p.ra = radiusMm;
  return p;
}

Primitive halfSpace(const Vec3& pointMm, const Vec3& outwardNormal) {
  const Vec3 n = outwardNormal.normalized();
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = helper.cross(n).normalized();
  Eigen::Matrix3d axes;
  axes << u, n.cross(u), n;
  Primitive p;
  p.shape = Shape::HalfSpace;
  p.placement = Placement::fromAxes(pointMm, axes);
  return p;
}

namespace {
double combine(double f, const Node& n, double v) {
  switch (n.blend) {
    case Blend::Union:
      return smoothMin(f, v, n.radiusMm);
    case Blend::Subtract:
      return smoothMax(f, -v, n.radiusMm);
    case Blend::Intersect:
      return smoothMax(f, v, n.radiusMm);
    case Blend::Bump:
      return f - n.radiusMm * v;
  }
  return f;
}

// The value a node combines: the primitive's field, or its bump weight.
double nodeValue(const Node& n, const Vec3& p) {
  return n.blend == Blend::Bump ? n.primitive.bumpWeight(p) : n.primitive.evaluate(p);
}
}  // namespace

void ImplicitBody::append(const ImplicitBody& other) {
  nodes_.insert(nodes_.end(), other.nodes_.begin(), other.nodes_.end());
}

ImplicitBody ImplicitBody::mirroredX() const {
  ImplicitBody m;
  for (const Node& n : nodes_) {
    Node c = n;
    c.primitive = n.primitive.mirroredX();
    m.add(std::move(c));
  }
  return m;
}

double ImplicitBody::evaluate(const Vec3& p) const {
  double f = kInf;
  for (const Node& n : nodes_) f = combine(f, n, nodeValue(n, p));
  return f;
}

double ImplicitBody::evaluate(const Vec3& p, const std::vector<int>& subset) const {
  double f = kInf;
  for (int i : subset) {
    const Node& n = nodes_[static_cast<size_t>(i)];
    f = combine(f, n, nodeValue(n, p));
  }
  return f;
}

double ImplicitBody::largestUnionRadius() const {
  double k = 0.0;
  for (const Node& n : nodes_)
    if (n.blend != Blend::Bump) k = std::max(k, n.radiusMm);
  return k;
}

void ImplicitBody::relevantNodes(const Vec3& centreMm, double radiusMm, double bandMm,
                                 const std::vector<int>& candidates, std::vector<int>& out) const {
  out.clear();
  // A union or subtraction node whose value stays above band + its blend radius + the largest
  // blend radius and bump height anywhere leaves every near-surface value bit-identical.
  double bump = 0.0;
  for (const Node& n : nodes_)
    if (n.blend == Blend::Bump) bump = std::max(bump, std::abs(n.radiusMm));
  const double margin = bandMm + largestUnionRadius() + bump;
  for (int i : candidates) {
    const Node& n = nodes_[static_cast<size_t>(i)];
    if (n.blend == Blend::Intersect) {
      out.push_back(i);
      continue;
    }
    if (n.blend == Blend::Bump) {
      // Exactly zero outside the support sphere.
      if ((centreMm - n.primitive.boundCentre()).norm() - radiusMm < n.primitive.boundRadius())
        out.push_back(i);
      continue;
    }
    const double v = n.primitive.evaluate(centreMm);
    if (v - kLipschitzBound * radiusMm <= margin + n.radiusMm) out.push_back(i);
  }
}

Eigen::AlignedBox3d ImplicitBody::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Node& n : nodes_) {
    if (n.blend != Blend::Union) continue;
    const double r = n.primitive.boundRadius() + n.radiusMm;
    const Vec3 c = n.primitive.boundCentre();
    box.extend(c - Vec3::Constant(r));
    box.extend(c + Vec3::Constant(r));
  }
  for (const Node& n : nodes_) {
    if (n.blend != Blend::Intersect || n.primitive.shape != Shape::HalfSpace) continue;
    const Vec3 normal = n.primitive.placement.localFromWorld.row(2).transpose();
    const Vec3 o = n.primitive.placement.origin;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(std::abs(normal[axis]) - 1.0) > 1e-12) continue;
      if (normal[axis] > 0)
        box.max()[axis] = std::min(box.max()[axis], o[axis] + n.radiusMm);
      else
        box.min()[axis] = std::max(box.min()[axis], o[axis] - n.radiusMm);
    }
  }
  return box;
}

}  // namespace exofit::mannequin::detail
