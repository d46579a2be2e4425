// SPDX-License-Identifier: GPL-3.0-or-later
// MakeHuman's public (CC0) asset files, read as they are: the hm08 base mesh with its vertex
// groups, the default skeleton's joints and bones, the skin weights, the left/right vertex
// mirror and the index of the morph targets. Coordinates stay in MakeHuman's own unit
// (decimetres) and axes (+Y up, +Z anterior, +X the subject's LEFT); docs/makehuman.md.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit::mannequin {

// Where the files sit inside an asset folder (MakeHuman's own data layout).
struct MakeHumanLayout {
  std::filesystem::path baseMesh = "3dobjs/base.obj";          // Wavefront OBJ with groups
  std::filesystem::path skeleton = "rigs/default.mhskel";      // JSON: bones, joints
  std::filesystem::path weights = "rigs/default_weights.mhw";  // JSON: bone → [vertex, weight]
  std::filesystem::path mirror = "mesh_metadata/hm08.mirror";  // lines "i j side"
  std::filesystem::path targets = "targets";                   // folder of *.target[.gz]
};

// One bone of the skeleton: its head and tail joints and its parent.
struct MakeHumanBone {
  std::string name;       // e.g. "upperarm01.L" (.L = subject's left, +X)
  std::string headJoint;  // key into MakeHumanAssets::joints, e.g. "upperarm01.L____head"
  std::string tailJoint;  // key into MakeHumanAssets::joints
  int parent = -1;        // index into MakeHumanAssets::bones, −1 for the root
};

// Linear-blend-skinning weights, one row of (bone, weight) per vertex, normalised so that each
// vertex's weights sum to 1 (the file's sums range 0.3–1.7). Compressed rows: the influences of
// vertex v are [offsets[v], offsets[v+1]).
struct SkinWeights {
  std::vector<int> offsets;     // #V+1
  std::vector<int> bones;       // bone index per influence
  std::vector<double> weights;  // weight per influence, > 0
};

// Everything of an asset folder except the morph targets themselves (read per subject).
struct MakeHumanAssets {
  std::filesystem::path directory;  // the asset folder as given
  Vertices baseDm;                  // #V×3 base-mesh vertices (body and helpers), decimetres
  Faces bodyTriangles;              // the "body" group's polygons, fan-triangulated
  int bodyPolygonCount = 0;         // polygons of the "body" group before triangulation
  int bodyVertexCount = 0;          // the body group uses exactly vertices 0 … this − 1
  std::map<std::string, std::vector<int>> groups;  // OBJ group → sorted vertex indices
  std::vector<MakeHumanBone> bones;
  std::map<std::string, int> boneIndex;                  // bone name → index into bones
  std::map<std::string, std::vector<int>> joints;        // joint name → vertex indices
  SkinWeights skin;                                      // per vertex, every vertex weighted
  std::vector<int> mirror;                               // vertex → its left/right mirror vertex
  std::map<std::string, std::filesystem::path> targets;  // "measure/x-incr.target" → file

  Eigen::Index vertexCount() const { return baseDm.rows(); }
};

// Reads the asset folder `directory`. Errors (each names the file): FileNotFound (folder or a
// file missing; the message names the expected layout), NotARegularFile, FileUnreadable,
// EmptyFile, MalformedFile (syntax, no "body" group, a body group that is not a prefix of the
// vertex list, a joint-less bone, a vertex without skin weights, a mirror file of the wrong
// length), NonFiniteValue, IndexOutOfRange (a face, joint, weight or mirror index past the
// vertex count).
Result<MakeHumanAssets> loadMakeHumanAssets(const std::filesystem::path& directory,
                                            const MakeHumanLayout& layout = {});

// A morph target: offsets (decimetres) added to the listed vertices.
struct MorphTarget {
  std::vector<int> indices;  // vertex indices, 0-based into the base mesh
  Vertices offsetsDm;        // one row per index
};

// Reads a target file, gzip-compressed (".target.gz") or plain text (".target"): lines
// "index dx dy dz"; '#' comments and lines without exactly 4 fields are skipped, as MakeHuman
// does. Errors: FileNotFound, FileUnreadable, MalformedFile (bad gzip stream or number),
// TruncatedFile (gzip stream cut short), NonFiniteValue, IndexOutOfRange (index ≥ vertexCount).
Result<MorphTarget> readMorphTarget(const std::filesystem::path& file, Eigen::Index vertexCount);

// The file of the target named `name` in the folder's index. `name` may be the indexed name
// ("measure/measure-upperarm-length-incr.target"), that name without ".target" or with
// ".target.gz", prefixed with "targets/" or with the path of the folder's targets/, or a bare
// file stem that is unique in the folder ("measure-upperarm-length-incr"). Error: InvalidArgument naming the target and how to list
// the available ones.
Result<std::string> resolveTargetName(const MakeHumanAssets& assets, std::string_view name);

// Mean position of the vertices `indices` of `vertices` (MakeHuman's joint position rule).
Eigen::Vector3d meanOfVertices(const Vertices& vertices, const std::vector<int>& indices);

}  // namespace exofit::mannequin
