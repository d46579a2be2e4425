// SPDX-License-Identifier: GPL-3.0-or-later
// Turns a solid given by a signed distance bound into a repaired, closed triangle mesh: the
// function is sampled sparsely on an OpenVDB level set (only near its zero set), meshed by
// OpenVDB's volume-to-mesh and cleaned by repairSolid.
#pragma once

#include <Eigen/Geometry>

#include "exofit/cadgen/mesh_repair.h"
#include "exofit/cadgen/sdf_primitives.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit::cadgen {

// A solid to mesh.
struct ImplicitSolid {
  DistanceFunction signedDistanceMm = {};  // < 0 inside; thread-safe
  Eigen::AlignedBox3d boundsMm = {};       // the solid lies inside this box
  double lipschitz = 1.0;                  // bound on |∇f|; > 1 widens the sparse evaluation
};

struct MeshingOptions {
  double voxelMm = 0.5;     // level-set voxel size
  double adaptivity = 0.0;  // OpenVDB: 0 keeps every voxel face, up to 1 merges flat areas
  long long maxVoxels = 150'000'000;  // refuse to sample more voxels than this (memory guard)
  RepairOptions repair = {};          // how the mesh is repaired
};

// What the meshing evaluated and repaired.
struct MeshingReport {
  long long functionEvaluations = 0;
  long long nearLeaves = 0;  // 8³-voxel blocks sampled in full
  RepairReport repair = {};
};

// The box inside which meshImplicit evaluates the solid at `voxelMm`: its bounds grown by the
// narrow band and two voxels. Outside it the mesher takes the Lipschitz bound times the
// distance to the bounds instead (a valid bound, since the solid lies inside its bounds), so a
// function that is costly far from its part (a skin distance, exact outside its lattice) is
// never called there.
Eigen::AlignedBox3d samplingBox(const Eigen::AlignedBox3d& boundsMm, double voxelMm);

// Meshes `solid` at `options.voxelMm`. Errors: InvalidArgument (voxel ≤ 0, empty or non-finite
// bounds, more voxels than maxVoxels), ProcessingFailed (the solid is empty at this resolution,
// or the mesh could not be repaired).
Result<Mesh> meshImplicit(const ImplicitSolid& solid, const MeshingOptions& options = {},
                          MeshingReport* report = nullptr);

}  // namespace exofit::cadgen
