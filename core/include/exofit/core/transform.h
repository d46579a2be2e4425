// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid transforms, named targetFromSource: bodyFromScan * scanFromCamera == bodyFromCamera.
// Translations in mm, rotations proper (det +1).
#pragma once

#include <Eigen/Geometry>

#include "exofit/core/mesh.h"

namespace exofit {

using Rigid3 = Eigen::Isometry3d;

// The rigid transform with rotation `targetFromSourceRotation` and translation `translationMm`.
Rigid3 makeRigid(const Eigen::Matrix3d& targetFromSourceRotation,
                 const Eigen::Vector3d& translationMm);

// Rotation of `angleRad` about the unit axis `axis`, through the point `centreMm`.
Rigid3 rotationAbout(const Eigen::Vector3d& centreMm, const Eigen::Vector3d& axis, double angleRad);

// Every row of `points` mapped by `targetFromSource`.
Vertices transformPoints(const Rigid3& targetFromSource, const Vertices& points);

// Every row of `directions` rotated (not translated) by `targetFromSource`.
Vertices transformDirections(const Rigid3& targetFromSource, const Vertices& directions);

// The mesh with its vertices mapped; faces and colours unchanged.
Mesh transformMesh(const Rigid3& targetFromSource, const Mesh& mesh);

// True when `rotation` is orthonormal with determinant +1 to within `tolerance`.
bool isProperRotation(const Eigen::Matrix3d& rotation, double tolerance = 1e-9);

}  // namespace exofit
