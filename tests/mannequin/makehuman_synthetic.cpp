// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_synthetic.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <vector>

namespace exofit::test {

namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

Eigen::Vector3d mirrored(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }

}  // namespace

void writeGzip(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  gzFile f = gzopen(path.c_str(), "wb9");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
}

void writeSyntheticAssets(const std::filesystem::path& dir,
                          const std::map<std::string, std::string>& replace) {
  const SyntheticArm arm;
  const SyntheticIndices ix;
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1) ? 1.0 : -1.0, (i & 2) ? 6.0 : 3.0, (i & 4) ? 0.8 : -0.8);
  auto ring = [&](const Eigen::Vector3d& c) {
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, 0, 0.3),
                                     Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d(0, 0, -0.3)})
      v.push_back(c + d);
  };
  const auto leftSkin = [&] {
    ring(0.5 * (arm.gh + arm.elbow));
    ring(arm.elbow + Eigen::Vector3d(0, 0.05, 0));
    ring(0.5 * (arm.elbow + arm.wrist));
  };
  leftSkin();
  for (int i = ix.upperArmLeft; i < ix.upperArmLeft + 12; ++i) v.push_back(mirrored(v[i]));
  const std::vector<Eigen::Vector3d> joints{arm.sc,    arm.scapula, arm.gh,
                                            arm.elbow, arm.wrist,   arm.handEnd};
  for (const auto& p : joints) v.push_back(p);
  for (const auto& p : joints) v.push_back(mirrored(p));
  v.emplace_back(-0.1, -8.0, 0.0);
  v.emplace_back(0.1, -8.0, 0.0);
  v.emplace_back(0.0, -8.0, 0.1);

  std::string obj = "# synthetic test mesh (not MakeHuman data)\n";
  for (const auto& p : v) obj += fmt::format("v {:.6f} {:.6f} {:.6f}\n", p.x(), p.y(), p.z());
  obj += "vt 0 0\ng body\ns off\n";
  const int cube[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                          {2, 6, 7, 3}, {1, 3, 7, 5}, {0, 4, 6, 2}};
  for (const auto& f : cube)
    obj += fmt::format("f {}/1 {}/1 {}/1 {}/1\n", f[0] + 1, f[1] + 1, f[2] + 1, f[3] + 1);
  for (int q = ix.upperArmLeft; q < ix.bodyCount; q += 4)
    obj += fmt::format("f {} {} {} {}\n", q + 1, q + 2, q + 3, q + 4);
  obj += fmt::format("g joint-ground\nf {} {} {}\n", ix.groundFirst + 1, ix.groundFirst + 2,
                     ix.groundFirst + 3);

  // Bones with MakeHuman's arm names; one-vertex joints.
  std::string jointsJson, bonesJson;
  auto joint = [&](const std::string& name, std::vector<int> list) {
    jointsJson +=
        fmt::format("{}\"{}\": [{}]", jointsJson.empty() ? "" : ",", name, fmt::join(list, ","));
  };
  auto bone = [&](const std::string& name, const std::string& parent) {
    bonesJson += fmt::format(
        "{}\"{}\": {{\"head\": \"{}____head\", \"tail\": \"{}____tail\", \"parent\": {}}}",
        bonesJson.empty() ? "" : ",", name, name, name,
        parent.empty() ? "null" : "\"" + parent + "\"");
  };
  joint("root____head", {0});
  joint("root____tail", {2});
  bone("root", "");
  std::string weights;
  auto weight = [&](const std::string& b, const std::vector<std::pair<int, double>>& list) {
    std::string entries;
    for (const auto& [i, w] : list)
      entries += fmt::format("{}[{}, {}]", entries.empty() ? "" : ",", i, w);
    weights += fmt::format("{}\"{}\": [{}]", weights.empty() ? "" : ",", b, entries);
  };
  std::vector<std::pair<int, double>> rootWeights;
  for (int i = 0; i < 8; ++i) rootWeights.emplace_back(i, 0.9);
  for (int i = ix.groundFirst; i < ix.total; ++i) rootWeights.emplace_back(i, 1.0);
  weight("root", rootWeights);
  for (const char* s : {"L", "R"}) {
    const int j0 = std::string(s) == "L" ? ix.jointsLeft : ix.jointsRight;
    const int skin = std::string(s) == "L" ? 0 : ix.rightArmOffset;
    auto n = [s](const char* base) { return fmt::format("{}.{}", base, s); };
    joint(n("clavicle") + "____head", {j0});
    joint(n("clavicle") + "____tail", {j0 + 1});
    joint(n("shoulder01") + "____head", {j0 + 1});
    joint(n("shoulder01") + "____tail", {j0 + 2});
    joint(n("upperarm01") + "____head", {j0 + 2});
    joint(n("upperarm01") + "____tail", {ix.upperArmLeft + skin, ix.upperArmLeft + skin + 2});
    joint(n("upperarm02") + "____head", {ix.upperArmLeft + skin, ix.upperArmLeft + skin + 2});
    joint(n("upperarm02") + "____tail", {j0 + 3});
    joint(n("lowerarm01") + "____head", {j0 + 3});
    joint(n("lowerarm01") + "____tail", {j0 + 3, j0 + 4});
    joint(n("lowerarm02") + "____head", {j0 + 3, j0 + 4});
    joint(n("lowerarm02") + "____tail", {j0 + 4});
    joint(n("wrist") + "____head", {j0 + 4});
    joint(n("wrist") + "____tail", {j0 + 5});
    bone(n("clavicle"), "root");
    bone(n("shoulder01"), n("clavicle"));
    bone(n("upperarm01"), n("shoulder01"));
    bone(n("upperarm02"), n("upperarm01"));
    bone(n("lowerarm01"), n("upperarm02"));
    bone(n("lowerarm02"), n("lowerarm01"));
    bone(n("wrist"), n("lowerarm02"));
    weight(n("clavicle"), {{j0, 1.0}});
    weight(n("shoulder01"), {{j0 + 1, 1.0}});
    std::vector<std::pair<int, double>> upper{{j0 + 2, 1.0}}, upper2{{j0 + 3, 1.0}}, lower{},
        lower2{{j0 + 4, 1.0}};
    for (int k = 0; k < 4; ++k) {
      upper.emplace_back(ix.upperArmLeft + skin + k, 1.0);
      upper2.emplace_back(ix.elbowSkinLeft + skin + k, 0.5);
      lower.emplace_back(ix.elbowSkinLeft + skin + k, 0.5);
      lower.emplace_back(ix.forearmLeft + skin + k, 1.0);
    }
    weight(n("upperarm01"), upper);
    weight(n("upperarm02"), upper2);
    weight(n("lowerarm01"), lower);
    weight(n("lowerarm02"), lower2);
    weight(n("wrist"), {{j0 + 5, 1.0}});
  }
  const std::string skeleton = fmt::format(
      "{{\"name\": \"synthetic test skeleton\", \"bones\": {{{}}}, \"joints\": {{{}}}, "
      "\"planes\": {{}}}}",
      bonesJson, jointsJson);
  const std::string weightsDoc =
      fmt::format("{{\"name\": \"synthetic\", \"weights\": {{{}}}}}", weights);

  // The mirror by matching reflected positions.
  std::string mirror;
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::size_t best = i;
    for (std::size_t k = 0; k < v.size(); ++k)
      if ((v[k] - mirrored(v[i])).norm() < (v[best] - mirrored(v[i])).norm()) best = k;
    mirror += fmt::format("{} {} {}\n", i, best, best == i ? 'm' : (v[i].x() > 0 ? 'l' : 'r'));
  }

  std::map<std::string, std::string> files{
      {"3dobjs/base.obj", obj},
      {"rigs/default.mhskel", skeleton},
      {"rigs/default_weights.mhw", weightsDoc},
      {"mesh_metadata/hm08.mirror", mirror},
      {"targets/torso/plain-test.target", "# plain text target\n0 0.1 0 0\n1 0.1 0 0\n"},
  };
  for (auto& [path, text] : files) {
    const auto it = replace.find(path);
    writeText(dir / path, it == replace.end() ? text : it->second);
  }
  // The test modifier lengthens (incr) or shortens (decr) the left humerus.
  const int elbowL = ix.jointsLeft + 3;
  const std::string header = "# synthetic target\n# comment line\n";
  for (const auto& [name, sign] : {std::pair{"incr", 1.0}, std::pair{"decr", -1.0}}) {
    const std::string rel = fmt::format("targets/measure/measure-test-{}.target.gz", name);
    const auto it = replace.find(rel);
    const std::string text =
        header + fmt::format("{} {:.3f} {:.3f} 0\n7 0.5 0.5\n", elbowL, sign * 0.3, sign * -0.3);
    writeGzip(dir / rel, it == replace.end() ? text : it->second);
  }
}

}  // namespace exofit::test
