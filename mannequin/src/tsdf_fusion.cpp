// SPDX-License-Identifier: GPL-3.0-or-later
// The only translation unit of the scan simulator that includes OpenVDB.
#include "tsdf_fusion.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>

namespace exofit::mannequin::detail {

struct TsdfFusion::Impl {
  double voxelMm = 1.0;
  double truncationMm = 3.0;
  openvdb::math::Transform::Ptr transform;  // index ijk ↔ world ijk·voxel (voxel centres)
  openvdb::FloatGrid::Ptr weightedSum;      // Σ w·d over the observations of each voxel
  openvdb::FloatGrid::Ptr weightSum;        // Σ w
  openvdb::MaskGrid::Ptr band;              // the voxels the current range image updates
};

TsdfFusion::TsdfFusion(double voxelMm, double truncationMm) : impl_(std::make_unique<Impl>()) {
  openvdb::initialize();
  impl_->voxelMm = voxelMm;
  impl_->truncationMm = truncationMm;
  impl_->transform = openvdb::math::Transform::createLinearTransform(voxelMm);
  impl_->weightedSum = openvdb::FloatGrid::create(0.0f);
  impl_->weightSum = openvdb::FloatGrid::create(0.0f);
  impl_->weightedSum->setTransform(impl_->transform);
  impl_->weightSum->setTransform(impl_->transform);
  impl_->band = openvdb::MaskGrid::create(false);
  impl_->band->setTransform(impl_->transform);
}

TsdfFusion::~TsdfFusion() = default;

void TsdfFusion::integrate(const RangeImage& image) {
  const Impl& m = *impl_;
  // The band to update: the voxels of the samples, dilated by the truncation distance. Voxels
  // outside it keep their state, as in KinectFusion's truncated update.
  // The mask keeps its nodes from view to view (only their bits are cleared), which spares
  // allocating and zeroing the large upper nodes for every image.
  openvdb::MaskGrid& band = *m.band;
  for (auto leaf = band.tree().beginLeaf(); leaf; ++leaf) leaf->setValuesOff();
  {
    auto mark = band.getAccessor();
    for (int j = 0; j < image.height; ++j)
      for (int i = 0; i < image.width; ++i) {
        const float range = image.rangeMm[static_cast<size_t>(j * image.width + i)];
        if (std::isnan(range)) continue;
        const Eigen::Vector3d p = image.centreMm + double(range) * image.rayDirection(i, j);
        mark.setValueOn(openvdb::Coord(static_cast<int>(std::lround(p.x() / m.voxelMm)),
                                       static_cast<int>(std::lround(p.y() / m.voxelMm)),
                                       static_cast<int>(std::lround(p.z() / m.voxelMm))));
      }
  }
  const int bandVoxels = static_cast<int>(std::ceil(m.truncationMm / m.voxelMm));
  openvdb::tools::dilateActiveValues(band.tree(), bandVoxels, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                     openvdb::tools::IGNORE_TILES);

  // Projective signed distance (Curless & Levoy 1996 §4; Newcombe et al. 2011 eq. 6–7): the
  // measured range of the pixel the voxel projects to, minus the voxel's own range, truncated,
  // averaged with weights.
  const Eigen::Vector3d right = image.axes.col(0);
  const Eigen::Vector3d up = image.axes.col(1);
  const Eigen::Vector3d forward = image.axes.col(2);
  auto sum = m.weightedSum->getAccessor();
  auto weight = m.weightSum->getAccessor();
  for (auto it = band.cbeginValueOn(); it; ++it) {
    const openvdb::Coord ijk = it.getCoord();
    const Eigen::Vector3d q =
        m.voxelMm * Eigen::Vector3d(ijk.x(), ijk.y(), ijk.z()) - image.centreMm;
    const double z = q.dot(forward);
    if (z <= 0.0) continue;
    const long i = std::lround((q.dot(right) / z - image.x0) / image.pitch);
    const long j = std::lround((q.dot(up) / z - image.y0) / image.pitch);
    if (i < 0 || j < 0 || i >= image.width || j >= image.height) continue;
    const size_t pixel = static_cast<size_t>(j * image.width + i);
    const float range = image.rangeMm[pixel];
    if (std::isnan(range)) continue;
    const double sdf = double(range) - q.norm();
    if (sdf < -m.truncationMm) continue;  // hidden behind the measured surface
    const double w = image.weight[pixel];
    const double truncated = std::min(sdf, m.truncationMm);
    sum.setValue(ijk, static_cast<float>(sum.getValue(ijk) + w * truncated));
    weight.setValue(ijk, static_cast<float>(weight.getValue(ijk) + w));
  }
}

long long TsdfFusion::voxelCount() const {
  return static_cast<long long>(impl_->weightSum->activeVoxelCount());
}

Mesh TsdfFusion::extractObservedSurface(double minWeight) const {
  const Impl& m = *impl_;
  // The field itself: the weighted mean per voxel; unobserved voxels read as free space.
  openvdb::FloatGrid::Ptr field = m.weightedSum->deepCopy();
  field->tree().root().setBackground(static_cast<float>(m.truncationMm), true);
  auto weight = m.weightSum->getConstAccessor();
  for (auto it = field->beginValueOn(); it; ++it) {
    const float w = weight.getValue(it.getCoord());
    it.setValue(w > 0.0f ? *it / w : static_cast<float>(m.truncationMm));
  }

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*field, points, triangles, quads, 0.0, 0.0, true);

  // A cell was observed when all eight voxels at its corners were: the polygon vertex of a cell
  // lies inside it, so its floor in index space names the cell.
  auto observed = [&](const openvdb::Vec3s& p) {
    const openvdb::Vec3d index = m.transform->worldToIndex(openvdb::Vec3d(p));
    const openvdb::Coord base(static_cast<int>(std::floor(index.x())),
                              static_cast<int>(std::floor(index.y())),
                              static_cast<int>(std::floor(index.z())));
    for (int dx = 0; dx < 2; ++dx)
      for (int dy = 0; dy < 2; ++dy)
        for (int dz = 0; dz < 2; ++dz)
          if (weight.getValue(base.offsetBy(dx, dy, dz)) < minWeight) return false;
    return true;
  };
  std::vector<char> keep(points.size());
  for (size_t i = 0; i < points.size(); ++i) keep[i] = observed(points[i]) ? 1 : 0;

  std::vector<Eigen::Vector3i> faces;
  faces.reserve(triangles.size() + 2 * quads.size());
  // OpenVDB winds its polygons counter-clockwise seen from the positive (outside) side.
  auto addTriangle = [&](unsigned a, unsigned b, unsigned c) {
    if (keep[a] && keep[b] && keep[c])
      faces.emplace_back(static_cast<int>(a), static_cast<int>(b), static_cast<int>(c));
  };
  for (const openvdb::Vec3I& t : triangles) addTriangle(t[0], t[1], t[2]);
  for (const openvdb::Vec4I& q : quads) {
    // Split along the shorter diagonal: the better-shaped pair of triangles.
    const double d02 = (points[q[0]] - points[q[2]]).lengthSqr();
    const double d13 = (points[q[1]] - points[q[3]]).lengthSqr();
    if (d02 <= d13) {
      addTriangle(q[0], q[1], q[2]);
      addTriangle(q[0], q[2], q[3]);
    } else {
      addTriangle(q[0], q[1], q[3]);
      addTriangle(q[1], q[2], q[3]);
    }
  }
  Mesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    mesh.vertices.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), points[i].z();
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    mesh.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  return mesh;
}

}  // namespace exofit::mannequin::detail
