// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_assets.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "makehuman_text.h"

namespace exofit::mannequin {

namespace {

using detail::forEachLine;
using detail::parseDouble;
using detail::parseInteger;
using detail::splitFields;

// Faces are listed per group; the vertex set of a group is the union of its faces' vertices.
struct ObjContents {
  std::vector<Eigen::Vector3d> vertices;
  std::map<std::string, std::vector<std::vector<int>>> groupFaces;
};

std::unexpected<Error> objError(ErrorCode code, const std::filesystem::path& path, int line,
                                std::string_view what) {
  return fail(code, fmt::format("{}:{}: {}", path.string(), line, what));
}

// Own OBJ reader: a general importer would re-index vertices and drop the groups, and both the
// hm08 vertex numbering and the groups are what the recipe relies on.
Result<ObjContents> parseObj(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return std::unexpected(text.error());
  ObjContents obj;
  std::string group = "default";
  Status parsed = forEachLine(*text, [&](std::string_view line, int number) -> Status {
    const auto fields = splitFields(line);
    if (fields.empty() || fields[0].front() == '#') return {};
    if (fields[0] == "v") {
      if (fields.size() < 4)
        return objError(ErrorCode::MalformedFile, path, number, "vertex with fewer than 3 numbers");
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        const auto value = parseDouble(fields[k + 1]);
        if (!value) return objError(ErrorCode::MalformedFile, path, number, "bad vertex number");
        if (!std::isfinite(*value))
          return objError(ErrorCode::NonFiniteValue, path, number, "non-finite vertex coordinate");
        p[k] = *value;
      }
      obj.vertices.push_back(p);
    } else if (fields[0] == "g") {
      group = fields.size() > 1 ? std::string(fields[1]) : std::string("default");
    } else if (fields[0] == "f") {
      if (fields.size() < 4)
        return objError(ErrorCode::MalformedFile, path, number, "face with fewer than 3 vertices");
      std::vector<int> face;
      for (std::size_t k = 1; k < fields.size(); ++k) {
        const std::string_view token = fields[k].substr(0, fields[k].find('/'));
        const auto index = parseInteger(token);
        if (!index || *index == 0)
          return objError(ErrorCode::MalformedFile, path, number, "bad face index");
        // OBJ indices are 1-based; negative ones count back from the last vertex read.
        const long long zeroBased =
            *index > 0 ? *index - 1 : static_cast<long long>(obj.vertices.size()) + *index;
        if (zeroBased < 0 || zeroBased >= static_cast<long long>(obj.vertices.size()))
          return objError(ErrorCode::IndexOutOfRange, path, number,
                          fmt::format("face index {} past the {} vertices read so far", *index,
                                      obj.vertices.size()));
        face.push_back(static_cast<int>(zeroBased));
      }
      obj.groupFaces[group].push_back(std::move(face));
    }
    return {};  // vt, vn, s, o, usemtl, mtllib: not needed
  });
  if (!parsed) return std::unexpected(parsed.error());
  if (obj.vertices.empty())
    return fail(ErrorCode::MalformedFile, fmt::format("{}: no vertices", path.string()));
  return obj;
}

Status loadBaseMesh(const std::filesystem::path& path, MakeHumanAssets& assets) {
  auto obj = parseObj(path);
  if (!obj) return std::unexpected(obj.error());
  const int n = static_cast<int>(obj->vertices.size());
  assets.baseDm.resize(n, 3);
  for (int i = 0; i < n; ++i) assets.baseDm.row(i) = obj->vertices[i].transpose();
  for (const auto& [name, faces] : obj->groupFaces) {
    std::vector<int> members;
    for (const auto& face : faces) members.insert(members.end(), face.begin(), face.end());
    std::ranges::sort(members);
    members.erase(std::unique(members.begin(), members.end()), members.end());
    assets.groups[name] = std::move(members);
  }
  const auto body = obj->groupFaces.find("body");
  if (body == obj->groupFaces.end())
    return fail(
        ErrorCode::MalformedFile,
        fmt::format("{}: no 'body' group; this is not a MakeHuman base mesh", path.string()));
  const std::vector<int>& bodyVertices = assets.groups.at("body");
  // The output keeps the base mesh's numbering, so the body must be the first vertices.
  if (bodyVertices.front() != 0 || bodyVertices.back() != static_cast<int>(bodyVertices.size()) - 1)
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: the 'body' group does not use exactly the first vertices "
                            "(0…N−1), as hm08 does",
                            path.string()));
  if (!assets.groups.contains("joint-ground"))
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: no 'joint-ground' group (the floor marker)", path.string()));
  assets.bodyVertexCount = static_cast<int>(bodyVertices.size());
  assets.bodyPolygonCount = static_cast<int>(body->second.size());
  std::vector<Eigen::Vector3i> triangles;
  for (const auto& face : body->second)
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
      triangles.emplace_back(face[0], face[k], face[k + 1]);
  assets.bodyTriangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    assets.bodyTriangles.row(static_cast<Eigen::Index>(t)) = triangles[t].transpose();
  return {};
}

Result<nlohmann::json> readJson(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return std::unexpected(text.error());
  nlohmann::json doc = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded())
    return fail(ErrorCode::MalformedFile, fmt::format("{}: not valid JSON", path.string()));
  return doc;
}

std::unexpected<Error> jsonError(const std::filesystem::path& path, std::string_view what) {
  return fail(ErrorCode::MalformedFile, fmt::format("{}: {}", path.string(), what));
}

Status checkIndex(long long index, Eigen::Index count, const std::filesystem::path& path,
                  std::string_view where) {
  if (index < 0 || index >= count)
    return fail(ErrorCode::IndexOutOfRange,
                fmt::format("{}: {} refers to vertex {}, but the base mesh has {} vertices",
                            path.string(), where, index, count));
  return {};
}

Status loadSkeleton(const std::filesystem::path& path, MakeHumanAssets& assets) {
  auto doc = readJson(path);
  if (!doc) return std::unexpected(doc.error());
  if (!doc->is_object() || !doc->contains("bones") || !(*doc)["bones"].is_object() ||
      !doc->contains("joints") || !(*doc)["joints"].is_object())
    return jsonError(path, "expected an object with 'bones' and 'joints' (a MakeHuman .mhskel)");
  for (const auto& [name, list] : (*doc)["joints"].items()) {
    if (!list.is_array() || list.empty())
      return jsonError(path, fmt::format("joints.{} is not a non-empty list of vertices", name));
    std::vector<int> indices;
    for (const auto& v : list) {
      if (!v.is_number_integer())
        return jsonError(path, fmt::format("joints.{} holds a non-integer", name));
      const long long index = v.get<long long>();
      if (Status s = checkIndex(index, assets.vertexCount(), path, "joints." + name); !s) return s;
      indices.push_back(static_cast<int>(index));
    }
    assets.joints[name] = std::move(indices);
  }
  // Bones come as an object keyed by name; sort by name so indices do not depend on JSON order.
  std::map<std::string, std::string> parents;
  for (const auto& [name, bone] : (*doc)["bones"].items()) {
    if (!bone.is_object() || !bone.contains("head") || !bone["head"].is_string() ||
        !bone.contains("tail") || !bone["tail"].is_string())
      return jsonError(path, fmt::format("bones.{} needs string 'head' and 'tail'", name));
    MakeHumanBone b{.name = name,
                    .headJoint = bone["head"].get<std::string>(),
                    .tailJoint = bone["tail"].get<std::string>()};
    for (const std::string* joint : {&b.headJoint, &b.tailJoint})
      if (!assets.joints.contains(*joint))
        return jsonError(path, fmt::format("bones.{} names the unknown joint '{}'", name, *joint));
    if (bone.contains("parent") && bone["parent"].is_string())
      parents[name] = bone["parent"].get<std::string>();
    assets.boneIndex[name] = static_cast<int>(assets.bones.size());
    assets.bones.push_back(std::move(b));
  }
  for (const auto& [child, parent] : parents) {
    const auto it = assets.boneIndex.find(parent);
    if (it == assets.boneIndex.end())
      return jsonError(path, fmt::format("bones.{} has the unknown parent '{}'", child, parent));
    assets.bones[assets.boneIndex.at(child)].parent = it->second;
  }
  // A parent chain longer than the bone count is a cycle.
  for (const MakeHumanBone& bone : assets.bones) {
    int steps = 0;
    for (int p = bone.parent; p >= 0; p = assets.bones[p].parent)
      if (++steps > static_cast<int>(assets.bones.size()))
        return jsonError(path, fmt::format("bones.{}: the parent chain is a cycle", bone.name));
  }
  return {};
}

Status loadWeights(const std::filesystem::path& path, MakeHumanAssets& assets) {
  auto doc = readJson(path);
  if (!doc) return std::unexpected(doc.error());
  if (!doc->is_object() || !doc->contains("weights") || !(*doc)["weights"].is_object())
    return jsonError(path, "expected an object with 'weights' (a MakeHuman .mhw)");
  const Eigen::Index n = assets.vertexCount();
  std::vector<std::vector<std::pair<int, double>>> perVertex(static_cast<std::size_t>(n));
  for (const auto& [boneName, list] : (*doc)["weights"].items()) {
    const auto bone = assets.boneIndex.find(boneName);
    if (bone == assets.boneIndex.end())
      return jsonError(path, fmt::format("weights for the unknown bone '{}'", boneName));
    if (!list.is_array()) return jsonError(path, fmt::format("weights.{} is not a list", boneName));
    for (const auto& pair : list) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_integer() ||
          !pair[1].is_number())
        return jsonError(path, fmt::format("weights.{} holds an entry that is not "
                                           "[vertex, weight]",
                                           boneName));
      const long long index = pair[0].get<long long>();
      if (Status s = checkIndex(index, n, path, "weights." + boneName); !s) return s;
      const double w = pair[1].get<double>();
      if (!std::isfinite(w))
        return fail(
            ErrorCode::NonFiniteValue,
            fmt::format("{}: weights.{} holds a non-finite weight", path.string(), boneName));
      if (w > 0.0) perVertex[static_cast<std::size_t>(index)].emplace_back(bone->second, w);
    }
  }
  SkinWeights& skin = assets.skin;
  skin.offsets.assign(1, 0);
  for (Eigen::Index v = 0; v < n; ++v) {
    auto& influences = perVertex[static_cast<std::size_t>(v)];
    if (influences.empty()) return jsonError(path, fmt::format("vertex {} has no skin weight", v));
    std::ranges::sort(influences);  // bone order: the blend sum does not depend on file order
    double sum = 0.0;
    for (const auto& [b, w] : influences) sum += w;
    for (const auto& [b, w] : influences) {
      skin.bones.push_back(b);
      skin.weights.push_back(w / sum);  // the file's per-vertex sums are not 1 (SOURCE.md)
    }
    skin.offsets.push_back(static_cast<int>(skin.bones.size()));
  }
  return {};
}

Status loadMirror(const std::filesystem::path& path, MakeHumanAssets& assets) {
  auto text = detail::readTextFile(path);
  if (!text) return std::unexpected(text.error());
  const Eigen::Index n = assets.vertexCount();
  assets.mirror.assign(static_cast<std::size_t>(n), -1);
  Status parsed = forEachLine(*text, [&](std::string_view line, int number) -> Status {
    const auto fields = splitFields(line);
    if (fields.empty() || fields[0].front() == '#') return {};
    const auto i = fields.size() >= 2 ? parseInteger(fields[0]) : std::nullopt;
    const auto j = fields.size() >= 2 ? parseInteger(fields[1]) : std::nullopt;
    if (!i || !j)
      return objError(ErrorCode::MalformedFile, path, number, "expected 'vertex mirror side'");
    for (const long long k : {*i, *j})
      if (Status s = checkIndex(k, n, path, fmt::format("line {}", number)); !s) return s;
    assets.mirror[static_cast<std::size_t>(*i)] = static_cast<int>(*j);
    return {};
  });
  if (!parsed) return parsed;
  const auto missing = std::ranges::find(assets.mirror, -1);
  if (missing != assets.mirror.end())
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: no mirror vertex for vertex {} (the file must list all {})",
                            path.string(), missing - assets.mirror.begin(), n));
  return {};
}

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

Status indexTargets(const std::filesystem::path& folder, MakeHumanAssets& assets) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    return fail(ErrorCode::FileNotFound,
                fmt::format("{}: no targets folder (expected MakeHuman's data/targets layout)",
                            folder.string()));
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file()) files.push_back(it->path());
  if (ec)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot list ({})", folder.string(), ec.message()));
  std::ranges::sort(files);
  for (const auto& file : files) {
    std::string name = file.lexically_relative(folder).generic_string();
    const bool gz = endsWith(name, ".target.gz");
    if (gz) name.resize(name.size() - 3);
    if (!gz && !endsWith(name, ".target")) continue;
    // The staged copies are gzipped; an upstream checkout has plain text. Prefer the .gz.
    if (gz || !assets.targets.contains(name)) assets.targets[name] = file;
  }
  return {};
}

}  // namespace

Result<MakeHumanAssets> loadMakeHumanAssets(const std::filesystem::path& directory,
                                            const MakeHumanLayout& layout) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec))
    return fail(ErrorCode::FileNotFound,
                fmt::format("{}: no such folder; give the MakeHuman asset folder (the one holding "
                            "3dobjs/, rigs/, targets/, mesh_metadata/)",
                            directory.string()));
  MakeHumanAssets assets;
  assets.directory = directory;
  Status loaded = loadBaseMesh(directory / layout.baseMesh, assets);
  if (loaded) loaded = loadSkeleton(directory / layout.skeleton, assets);
  if (loaded) loaded = loadWeights(directory / layout.weights, assets);
  if (loaded) loaded = loadMirror(directory / layout.mirror, assets);
  if (loaded) loaded = indexTargets(directory / layout.targets, assets);
  if (!loaded) return std::unexpected(loaded.error());
  return assets;
}

Result<MorphTarget> readMorphTarget(const std::filesystem::path& file, Eigen::Index vertexCount) {
  auto text = detail::readMaybeGzipFile(file);
  if (!text) return std::unexpected(text.error());
  // Plain arrays: a target has ~19 000 lines and this loop also runs in Debug test builds.
  std::vector<int> indices;
  std::vector<double> offsets;
  Status parsed = forEachLine(*text, [&](std::string_view line, int number) -> Status {
    if (line.empty() || line.front() == '#') return {};
    std::array<std::string_view, 5> fields;
    std::size_t count = 0;
    for (std::size_t i = 0; i < line.size() && count < fields.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      if (i > start) fields[count++] = line.substr(start, i - start);
    }
    if (count != 4) return {};  // MakeHuman skips such lines too
    const auto index = parseInteger(fields[0]);
    if (!index) return objError(ErrorCode::MalformedFile, file, number, "bad vertex index");
    if (*index < 0 || *index >= vertexCount)
      return objError(
          ErrorCode::IndexOutOfRange, file, number,
          fmt::format("vertex {} past the base mesh's {} vertices", *index, vertexCount));
    for (int k = 1; k <= 3; ++k) {
      const auto value = parseDouble(fields[k]);
      if (!value) return objError(ErrorCode::MalformedFile, file, number, "bad offset number");
      if (!std::isfinite(*value))
        return objError(ErrorCode::NonFiniteValue, file, number, "non-finite offset");
      offsets.push_back(*value);
    }
    indices.push_back(static_cast<int>(*index));
    return {};
  });
  if (!parsed) return std::unexpected(parsed.error());
  MorphTarget target;
  target.offsetsDm =
      Eigen::Map<const Vertices>(offsets.data(), static_cast<Eigen::Index>(indices.size()), 3);
  target.indices = std::move(indices);
  return target;
}

Result<std::string> resolveTargetName(const MakeHumanAssets& assets, std::string_view name) {
  std::string key(name);
  if (key.starts_with("targets/")) key.erase(0, 8);
  if (endsWith(key, ".gz")) key.resize(key.size() - 3);
  if (!endsWith(key, ".target")) key += ".target";
  if (assets.targets.contains(key)) return key;
  // A bare stem ("measure-upperarm-length-incr") is accepted when one file carries it, and so
  // is a path to the file inside the folder (".../targets/measure/…").
  std::vector<std::string> matches;
  for (const auto& [indexed, file] : assets.targets)
    if (endsWith(indexed, "/" + key) || endsWith(key, "/targets/" + indexed))
      matches.push_back(indexed);
  if (matches.size() == 1) return matches.front();
  if (matches.empty())
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("unknown target '{}' in {}; list them with 'exofit subject "
                    "--makehuman {} --list-targets'",
                    name, (assets.directory / "targets").string(), assets.directory.string()));
  return fail(ErrorCode::InvalidArgument,
              fmt::format("target '{}' is ambiguous ({} files match, e.g. '{}' and '{}'); give "
                          "the path below targets/",
                          name, matches.size(), matches[0], matches[1]));
}

Eigen::Vector3d meanOfVertices(const Vertices& vertices, const std::vector<int>& indices) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const int i : indices) sum += vertices.row(i).transpose();
  return sum / static_cast<double>(indices.size());
}

}  // namespace exofit::mannequin
