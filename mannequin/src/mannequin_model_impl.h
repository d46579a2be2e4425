// SPDX-License-Identifier: GPL-3.0-or-later
// What a MannequinModel holds (shared by the model, truth and mesher sources).
#pragma once

#include "exofit/mannequin/mannequin.h"
#include "mannequin_anatomy.h"

namespace exofit::mannequin {

struct MannequinModel::Impl {
  MannequinOptions options;  // measurements after the seed's variation
  detail::ShapeFactors shape;
  detail::Calibration calibration;
  detail::Anatomy anatomy;  // model frame (right scanned arm)
  bool mirrored = false;    // left scanned arm: mesh = mirror(model) + offset
  detail::Vec3 meshOffset = detail::Vec3::Zero();  // model → mesh translation, mm
  SubjectTruth truth;
  std::vector<std::string> warnings;

  detail::Vec3 toModel(const detail::Vec3& mesh) const {
    detail::Vec3 p = mesh - meshOffset;
    if (mirrored) p.x() = -p.x();
    return p;
  }
  detail::Vec3 toMesh(const detail::Vec3& model) const {
    detail::Vec3 p = model;
    if (mirrored) p.x() = -p.x();
    return p + meshOffset;
  }
  detail::Vec3 directionToMesh(const detail::Vec3& model) const {
    detail::Vec3 d = model;
    if (mirrored) d.x() = -d.x();
    return d;
  }
  double modelField(const detail::Vec3& model) const { return anatomy.body.evaluate(model); }
};

namespace detail {
// Fills impl.truth from impl.anatomy (everything except the mesh). Errors: ProcessingFailed
// when a landmark ray finds no skin (measurements that make the body implausible).
Status computeTruth(MannequinModel::Impl& impl);
}  // namespace detail

}  // namespace exofit::mannequin
