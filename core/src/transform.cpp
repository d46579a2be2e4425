// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/transform.h"

namespace exofit {

Rigid3 makeRigid(const Eigen::Matrix3d& targetFromSourceRotation,
                 const Eigen::Vector3d& translationMm) {
  Rigid3 t = Rigid3::Identity();
  t.linear() = targetFromSourceRotation;
  t.translation() = translationMm;
  return t;
}

Rigid3 rotationAbout(const Eigen::Vector3d& centreMm, const Eigen::Vector3d& axis,
                     double angleRad) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angleRad, axis.normalized()).toRotationMatrix();
  return makeRigid(r, centreMm - r * centreMm);
}

Vertices transformPoints(const Rigid3& targetFromSource, const Vertices& points) {
  Vertices out(points.rows(), 3);
  const Eigen::Matrix3d r = targetFromSource.linear();
  const Eigen::RowVector3d t = targetFromSource.translation().transpose();
  out.noalias() = points * r.transpose();
  out.rowwise() += t;
  return out;
}

Vertices transformDirections(const Rigid3& targetFromSource, const Vertices& directions) {
  Vertices out(directions.rows(), 3);
  out.noalias() = directions * targetFromSource.linear().transpose();
  return out;
}

Mesh transformMesh(const Rigid3& targetFromSource, const Mesh& mesh) {
  Mesh out = mesh;
  out.vertices = transformPoints(targetFromSource, mesh.vertices);
  return out;
}

bool isProperRotation(const Eigen::Matrix3d& rotation, double tolerance) {
  return (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <=
             tolerance &&
         std::abs(rotation.determinant() - 1.0) <= tolerance;
}

}  // namespace exofit
