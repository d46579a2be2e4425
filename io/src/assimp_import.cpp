// SPDX-License-Identifier: GPL-3.0-or-later
// assimp → core::Mesh. assimp parses; this file refuses what assimp would pass on unchecked
// (indices past the vertex array, NaN coordinates) before any post-processing step reads them,
// resolves the node graph and welds where the format needs it.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <malloc.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <optional>
#include <vector>

#include "mesh_import.h"
#include "vertex_welder.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

bool contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

// assimp reports failures as text only; the words it uses map to our codes.
ErrorCode classifyAssimpError(std::string_view message) {
  if (contains(message, "out of range")) return ErrorCode::IndexOutOfRange;
  if (contains(message, "too small") || contains(message, "nexpected end") ||
      contains(message, "truncated") || contains(message, "premature") ||
      contains(message, "End of file") || contains(message, "EOF"))
    return ErrorCode::TruncatedFile;
  if (contains(message, "No suitable reader") || contains(message, "suitable importer"))
    return ErrorCode::UnsupportedFormat;
  return ErrorCode::MalformedFile;
}

std::unexpected<Error> assimpFailure(const fs::path& path, MeshFormat format, std::string message) {
  message = oneLine(std::move(message));
  return fail(classifyAssimpError(message),
              fmt::format("{}: cannot be read as {} (assimp: {})", path.string(),
                          meshFormatName(format), message.empty() ? "no reason given" : message));
}

// Raw meshes straight from the importer: every index must point into its mesh and every
// coordinate be finite before Triangulate or our conversion dereferences them.
Status checkRawMeshes(const fs::path& path, const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (!mesh) continue;
    if (mesh->mNumVertices > 0 && !mesh->mVertices)
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}: mesh {} has no positions", path.string(), m));
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices)
          return fail(ErrorCode::IndexOutOfRange,
                      fmt::format("{}: face {} references vertex {}, but the file has {} vertices "
                                  "(0..{})",
                                  path.string(), f, face.mIndices[k], mesh->mNumVertices,
                                  static_cast<int64_t>(mesh->mNumVertices) - 1));
    }
    unsigned bad = 0, first = 0;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        if (bad++ == 0) first = v;
      }
    }
    if (bad > 0) {
      const aiVector3D& p = mesh->mVertices[first];
      return fail(ErrorCode::NonFiniteValue,
                  fmt::format("{}: {} {} NaN or infinite coordinates (first: vertex {} at {}, {}, "
                              "{})",
                              path.string(), bad, bad == 1 ? "vertex has" : "vertices have", first,
                              p.x, p.y, p.z));
    }
  }
  return {};
}

bool hasPolygons(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m)
    for (unsigned f = 0; f < scene.mMeshes[m]->mNumFaces; ++f)
      if (scene.mMeshes[m]->mFaces[f].mNumIndices > 3) return true;
  return false;
}

unsigned char toByte(float c) {
  const float clamped = std::isfinite(c) ? std::min(1.0f, std::max(0.0f, c)) : 0.0f;
  return static_cast<unsigned char>(std::lround(clamped * 255.0f));
}

// Gathers the triangles of every mesh instance in the node graph into one indexed mesh.
class SceneCollector {
 public:
  SceneCollector(const fs::path& path, const aiScene& scene, Weld weld)
      : path_(path), scene_(scene), weld_(weld) {
    if (weld_ != Weld::None) welder_.emplace(expectedVertices(scene));
  }

  Status collect() { return addNode(scene_.mRootNode, aiMatrix4x4(), 0); }

  ImportedMesh result() {
    ImportedMesh out;
    const bool welded = weld_ != Weld::None;
    const size_t nv = welded ? welder_->size() : xyz_.size() / 3;
    out.mesh.vertices.resize(static_cast<Eigen::Index>(nv), 3);
    for (size_t i = 0; i < nv * 3; ++i)
      out.mesh.vertices.data()[i] = welded ? welder_->positions()[i] : xyz_[i];
    out.mesh.faces.resize(static_cast<Eigen::Index>(tri_.size() / 3), 3);
    std::copy(tri_.begin(), tri_.end(), out.mesh.faces.data());
    if (allColored_ && rgb_.size() == nv * 3 && nv > 0) {
      out.mesh.colors.resize(static_cast<Eigen::Index>(nv), 3);
      std::copy(rgb_.begin(), rgb_.end(), out.mesh.colors.data());
    }
    if (weld_ == Weld::Report) out.weldedVertices = static_cast<Eigen::Index>(records_ - nv);
    out.droppedPrimitives = dropped_;
    return out;
  }

 private:
  static size_t expectedVertices(const aiScene& scene) {
    size_t n = 0;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) n += scene.mMeshes[m]->mNumVertices;
    return n / 4;  // STL corners: about six records per distinct vertex on a closed surface
  }

  Status addNode(const aiNode* node, const aiMatrix4x4& parent, int depth) {
    if (!node) return {};
    if (depth > 256)
      return fail(
          ErrorCode::MalformedFile,
          fmt::format("{}: node graph is deeper than 256 levels (a cycle?)", path_.string()));
    const aiMatrix4x4 transform = parent * node->mTransformation;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes[i] >= scene_.mNumMeshes)
        return fail(ErrorCode::IndexOutOfRange,
                    fmt::format("{}: a node references mesh {} of {}", path_.string(),
                                node->mMeshes[i], scene_.mNumMeshes));
      addMesh(*scene_.mMeshes[node->mMeshes[i]], transform);
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
      if (auto st = addNode(node->mChildren[c], transform, depth + 1); !st) return st;
    return {};
  }

  void addMesh(const aiMesh& mesh, const aiMatrix4x4& transform) {
    const bool identity = transform.IsIdentity();
    const bool colored = mesh.HasVertexColors(0);
    allColored_ = allColored_ && colored;
    records_ += mesh.mNumVertices;
    std::vector<uint32_t> index(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = identity ? mesh.mVertices[v] : transform * mesh.mVertices[v];
      if (weld_ == Weld::None) {
        index[v] = static_cast<uint32_t>(xyz_.size() / 3);
        xyz_.insert(xyz_.end(), {p.x, p.y, p.z});
        if (colored) pushColor(mesh.mColors[0][v]);
      } else {
        const size_t before = welder_->size();
        index[v] = welder_->add(p.x, p.y, p.z);
        if (colored && welder_->size() > before) pushColor(mesh.mColors[0][v]);
      }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++dropped_;
        continue;
      }
      for (unsigned k = 0; k < 3; ++k) tri_.push_back(static_cast<int>(index[face.mIndices[k]]));
    }
  }

  void pushColor(const aiColor4D& c) {
    rgb_.insert(rgb_.end(), {toByte(c.r), toByte(c.g), toByte(c.b)});
  }

  const fs::path& path_;
  const aiScene& scene_;
  Weld weld_;
  std::optional<ExactVertexWelder> welder_;  // only when welding
  std::vector<double> xyz_;
  std::vector<int> tri_;
  std::vector<unsigned char> rgb_;
  bool allColored_ = true;
  size_t records_ = 0;
  Eigen::Index dropped_ = 0;
};

}  // namespace

Result<ImportedMesh> importWithAssimp(const fs::path& path, MeshFormat format, Weld weld) {
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  try {
    // No post-processing at import: the raw arrays are checked first (checkRawMeshes).
    scene = importer.ReadFile(path.string(), 0);
    if (!scene) return assimpFailure(path, format, importer.GetErrorString());
    if (auto st = checkRawMeshes(path, *scene); !st) return std::unexpected(st.error());
    if (hasPolygons(*scene)) {
      scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
      if (!scene) return assimpFailure(path, format, importer.GetErrorString());
    }
  } catch (const std::bad_alloc&) {
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: ran out of memory while parsing; the file's counts are "
                            "implausible",
                            path.string()));
  } catch (const std::exception& e) {
    return assimpFailure(path, format, e.what());
  }
  if (!scene->mRootNode || scene->mNumMeshes == 0)
    return fail(ErrorCode::EmptyFile, fmt::format("{}: holds no mesh", path.string()));
  SceneCollector collector(path, *scene, weld);
  if (auto st = collector.collect(); !st) return std::unexpected(st.error());
  importer.FreeScene();
  // assimp allocates one small index array per face; glibc keeps those pages after the scene is
  // freed, and validation's arrays would then stack on top of them (docs/performance.md).
  ::malloc_trim(0);
  ImportedMesh out = collector.result();
  if (out.mesh.faces.rows() == 0)
    return fail(ErrorCode::EmptyFile,
                out.droppedPrimitives > 0
                    ? fmt::format("{}: holds no triangles, only {} points or line segments",
                                  path.string(), out.droppedPrimitives)
                    : fmt::format("{}: holds no triangles", path.string()));
  return out;
}

}  // namespace exofit::io::detail
