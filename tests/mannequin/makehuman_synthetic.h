// SPDX-License-Identifier: GPL-3.0-or-later
// A tiny asset folder in MakeHuman's layout, written by code into a temporary folder, so the
// readers and the arm posing can be tested (and corrupted) without the shared data. It is not
// MakeHuman data: a box torso, two 3-quad arm skins, one-vertex "joint cubes" for both arms, a
// skeleton with MakeHuman's arm bone names, weights and a mirror file.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>

namespace exofit::test {

// The rest positions (decimetres, MakeHuman axes) of the left arm's joints; the right arm is
// the mirror image x → −x.
struct SyntheticArm {
  Eigen::Vector3d sc{0.23, 6.0, 0.2};
  Eigen::Vector3d scapula{1.0, 6.1, 0.15};
  Eigen::Vector3d gh{1.8, 5.9, 0.2};
  Eigen::Vector3d elbow{3.44, 4.01, 0.17};
  Eigen::Vector3d wrist{4.6, 3.5, 1.9};
  Eigen::Vector3d handEnd{4.7, 3.3, 2.2};
};

// Vertex indices of the folder's mesh.
struct SyntheticIndices {
  int torsoFirst = 0;       // 8 torso vertices (weighted to "root", weight 0.9: tests normalising)
  int upperArmLeft = 8;     // 4 skin vertices weighted 100 % to upperarm01.L
  int elbowSkinLeft = 12;   // 4 skin vertices, half upperarm02.L, half lowerarm01.L
  int forearmLeft = 16;     // 4 skin vertices weighted 100 % to lowerarm01.L
  int rightArmOffset = 12;  // the right arm's skin vertices follow the left's (20 … 31)
  int bodyCount = 32;       // body vertices 0 … 31
  int jointsLeft = 32;      // sc, scapula, gh, elbow, wrist, handEnd (one vertex each)
  int jointsRight = 38;
  int groundFirst = 44;  // 3 vertices of the joint-ground triangle
  int total = 47;
};

// Writes the folder (3dobjs/base.obj, rigs/default.mhskel, rigs/default_weights.mhw,
// mesh_metadata/hm08.mirror, targets/measure/measure-test-{decr,incr}.target.gz and
// targets/torso/plain-test.target) below `dir`, replacing any file of the same name. The
// map overrides a file's text by its relative path (to corrupt it).
void writeSyntheticAssets(const std::filesystem::path& dir,
                          const std::map<std::string, std::string>& replace = {});

// Writes `text` gzip-compressed to `path`.
void writeGzip(const std::filesystem::path& path, const std::string& text);

}  // namespace exofit::test
