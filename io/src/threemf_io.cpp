// SPDX-License-Identifier: GPL-3.0-or-later
// 3MF through lib3mf 1.8, the consortium's reference implementation, for reading and writing.
// assimp 5.2's 3MF importer returns no mesh for objects that carry the production extension's
// p:UUID attribute, which lib3mf and current slicers write, so exofit does not use it.
#include <Model/COM/NMR_DLLInterfaces.h>
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "exofit/core/atomic_file.h"
#include "mesh_import.h"

#if defined(__SANITIZE_ADDRESS__)
// lib3mf 1.8.1 (Debian 12) leaks three libzip objects (480 bytes) per package it reads; a program
// that only creates a model, reads a file and releases both shows the same. LeakSanitizer is
// told to ignore allocations made inside libzip, which exofit itself does not call.
extern "C" const char* __lsan_default_suppressions() { return "leak:libzip.so\n"; }
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

// Owns one lib3mf object reference.
class Lib3mf {
 public:
  Lib3mf() = default;
  ~Lib3mf() {
    if (p_) NMR::lib3mf_release(p_);
  }
  Lib3mf(const Lib3mf&) = delete;
  Lib3mf& operator=(const Lib3mf&) = delete;
  NMR::PLib3MFBase* get() const { return p_; }
  NMR::PLib3MFBase** out() { return &p_; }

 private:
  NMR::PLib3MFBase* p_ = nullptr;
};

std::string lastError(NMR::PLib3MFBase* instance) {
  DWORD code = 0;
  LPCSTR message = nullptr;
  if (instance && NMR::lib3mf_getlasterror(instance, &code, &message) == LIB3MF_OK && message)
    return fmt::format("{} (code {})", message, code);
  return "no reason given";
}

// Row r of a 3MF transform maps a point: x'_r = Σ_c m[r][c]·x_c + m[r][3].
using Affine = Eigen::Matrix<double, 3, 4>;

Affine toAffine(const NMR::MODELTRANSFORM& t) {
  Affine a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = t.m_fFields[r][c];
  return a;
}

Affine compose(const Affine& outer, const Affine& inner) {
  Affine a;
  a.leftCols<3>() = outer.leftCols<3>() * inner.leftCols<3>();
  a.col(3) = outer.leftCols<3>() * inner.col(3) + outer.col(3);
  return a;
}

Affine identityAffine() {
  Affine a = Affine::Zero();
  a.leftCols<3>().setIdentity();
  return a;
}

class BuildCollector {
 public:
  explicit BuildCollector(const fs::path& path) : path_(path) {}

  Status addObject(NMR::PLib3MFModelObjectResource* object, const Affine& transform, int depth) {
    if (depth > 32)
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}: 3MF components nest deeper than 32 levels", path_.string()));
    DWORD type = 0;
    if (NMR::lib3mf_object_gettype(object, &type) == LIB3MF_OK &&
        type == NMR::MODELOBJECTTYPE_SUPPORT)
      return {};  // printing supports are not part of the body
    BOOL isMesh = 0, isComponents = 0;
    NMR::lib3mf_object_ismeshobject(object, &isMesh);
    NMR::lib3mf_object_iscomponentsobject(object, &isComponents);
    if (isMesh) return addMesh(object, transform);
    if (!isComponents) return {};
    DWORD count = 0;
    NMR::lib3mf_componentsobject_getcomponentcount(object, &count);
    for (DWORD i = 0; i < count; ++i) {
      Lib3mf component, child;
      if (NMR::lib3mf_componentsobject_getcomponent(object, i, component.out()) != LIB3MF_OK ||
          NMR::lib3mf_component_getobjectresource(component.get(), child.out()) != LIB3MF_OK)
        return malformed("a component references a missing object");
      Affine local = identityAffine();
      BOOL has = 0;
      NMR::MODELTRANSFORM t;
      if (NMR::lib3mf_component_hastransform(component.get(), &has) == LIB3MF_OK && has &&
          NMR::lib3mf_component_gettransform(component.get(), &t) == LIB3MF_OK)
        local = toAffine(t);
      if (auto st = addObject(child.get(), compose(transform, local), depth + 1); !st) return st;
    }
    return {};
  }

  std::vector<double> xyz;
  std::vector<int> tri;

 private:
  Status addMesh(NMR::PLib3MFModelMeshObject* mesh, const Affine& transform) {
    DWORD nv = 0, nt = 0;
    if (NMR::lib3mf_meshobject_getvertexcount(mesh, &nv) != LIB3MF_OK ||
        NMR::lib3mf_meshobject_gettrianglecount(mesh, &nt) != LIB3MF_OK)
      return malformed(lastError(mesh));
    std::vector<NMR::MODELMESHVERTEX> vertices(nv);
    std::vector<NMR::MODELMESHTRIANGLE> triangles(nt);
    DWORD got = 0;
    if ((nv > 0 &&
         NMR::lib3mf_meshobject_getvertices(mesh, vertices.data(), nv, &got) != LIB3MF_OK) ||
        (nt > 0 &&
         NMR::lib3mf_meshobject_gettriangleindices(mesh, triangles.data(), nt, &got) != LIB3MF_OK))
      return malformed(lastError(mesh));
    const auto base = static_cast<int64_t>(xyz.size() / 3);
    for (const NMR::MODELMESHVERTEX& v : vertices) {
      const Eigen::Vector3d p(v.m_fPosition[0], v.m_fPosition[1], v.m_fPosition[2]);
      const Eigen::Vector3d q = transform.leftCols<3>() * p + transform.col(3);
      xyz.insert(xyz.end(), {q.x(), q.y(), q.z()});
    }
    for (DWORD t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const DWORD index = triangles[t].m_nIndices[k];
        if (index >= nv)
          return fail(ErrorCode::IndexOutOfRange,
                      fmt::format("{}: triangle {} references vertex {}, but its object has {} "
                                  "vertices",
                                  path_.string(), t, index, nv));
        tri.push_back(static_cast<int>(base + index));
      }
    return {};
  }

  std::unexpected<Error> malformed(const std::string& why) {
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: is not a readable 3MF model (lib3mf: {})", path_.string(), why));
  }

  const fs::path& path_;
};

// The declared unit: one exofit has, or a factor to mm for the others.
std::pair<std::optional<LengthUnit>, double> unitOf(DWORD unit) {
  switch (unit) {
    case NMR::MODELUNIT_MICROMETER:
      return {LengthUnit::Millimetre, 0.001};
    case NMR::MODELUNIT_CENTIMETER:
      return {LengthUnit::Centimetre, 1.0};
    case NMR::MODELUNIT_INCH:
      return {LengthUnit::Millimetre, 25.4};
    case NMR::MODELUNIT_FOOT:
      return {LengthUnit::Millimetre, 304.8};
    case NMR::MODELUNIT_METER:
      return {LengthUnit::Metre, 1.0};
    default:
      return {LengthUnit::Millimetre, 1.0};
  }
}

}  // namespace

Result<ImportedMesh> read3mf(const fs::path& path) {
  Lib3mf model, reader, items;
  auto unreadable = [&](NMR::PLib3MFBase* where) {
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: is not a readable 3MF package (lib3mf: {})", path.string(),
                            lastError(where)));
  };
  if (NMR::lib3mf_createmodel(model.out()) != LIB3MF_OK ||
      NMR::lib3mf_model_queryreader(model.get(), "3mf", reader.out()) != LIB3MF_OK)
    return fail(ErrorCode::ProcessingFailed, "lib3mf could not create a reader");
  if (NMR::lib3mf_reader_readfromfileutf8(reader.get(), path.c_str()) != LIB3MF_OK)
    return unreadable(reader.get());
  DWORD unit = NMR::MODELUNIT_MILLIMETER;
  NMR::lib3mf_model_getunit(model.get(), &unit);
  if (NMR::lib3mf_model_getbuilditems(model.get(), items.out()) != LIB3MF_OK)
    return unreadable(model.get());
  BuildCollector collector(path);
  BOOL more = 0;
  while (NMR::lib3mf_builditemiterator_movenext(items.get(), &more) == LIB3MF_OK && more) {
    Lib3mf item, object;
    if (NMR::lib3mf_builditemiterator_getcurrent(items.get(), item.out()) != LIB3MF_OK ||
        NMR::lib3mf_builditem_getobjectresource(item.get(), object.out()) != LIB3MF_OK)
      return unreadable(items.get());
    Affine transform = identityAffine();
    BOOL has = 0;
    NMR::MODELTRANSFORM t;
    if (NMR::lib3mf_builditem_hasobjecttransform(item.get(), &has) == LIB3MF_OK && has &&
        NMR::lib3mf_builditem_getobjecttransform(item.get(), &t) == LIB3MF_OK)
      transform = toAffine(t);
    if (auto st = collector.addObject(object.get(), transform, 0); !st)
      return std::unexpected(st.error());
  }
  if (collector.tri.empty())
    return fail(ErrorCode::EmptyFile,
                fmt::format("{}: 3MF build holds no triangles", path.string()));
  const auto [declared, toFileUnit] = unitOf(unit);
  ImportedMesh out;
  out.encoding = "zip";
  out.declaredUnit = declared;
  out.mesh.vertices.resize(static_cast<Eigen::Index>(collector.xyz.size() / 3), 3);
  for (size_t i = 0; i < collector.xyz.size(); ++i)
    out.mesh.vertices.data()[i] = collector.xyz[i] * toFileUnit;
  out.mesh.faces.resize(static_cast<Eigen::Index>(collector.tri.size() / 3), 3);
  std::copy(collector.tri.begin(), collector.tri.end(), out.mesh.faces.data());
  if (auto e = nonFiniteVertexError(path, out.mesh.vertices)) return std::unexpected(*e);
  return out;
}

Status write3mf(const fs::path& path, const Mesh& mesh, LengthUnit unit) {
  auto failed = [&](const std::string& why) {
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot write 3MF (lib3mf: {})", path.string(), why));
  };
  Lib3mf model, object, item, writer;
  if (NMR::lib3mf_createmodel(model.out()) != LIB3MF_OK) return failed("cannot create a model");
  // 3MF declares mm, cm and m (and inch, foot, micron) but no decimetre: dm goes out in mm.
  double scale = 1.0;
  DWORD modelUnit = NMR::MODELUNIT_MILLIMETER;
  switch (unit) {
    case LengthUnit::Millimetre:
      break;
    case LengthUnit::Centimetre:
      modelUnit = NMR::MODELUNIT_CENTIMETER;
      break;
    case LengthUnit::Decimetre:
      scale = 100.0;
      break;
    case LengthUnit::Metre:
      modelUnit = NMR::MODELUNIT_METER;
      break;
  }
  NMR::lib3mf_model_setunit(model.get(), modelUnit);
  if (NMR::lib3mf_model_addmeshobject(model.get(), object.out()) != LIB3MF_OK)
    return failed(lastError(model.get()));
  NMR::lib3mf_object_setnameutf8(object.get(), "exofit mesh");
  std::vector<NMR::MODELMESHVERTEX> vertices(static_cast<size_t>(mesh.vertexCount()));
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k)
      vertices[static_cast<size_t>(v)].m_fPosition[k] =
          static_cast<float>(scale * mesh.vertices(v, k));
  std::vector<NMR::MODELMESHTRIANGLE> triangles(static_cast<size_t>(mesh.faceCount()));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k)
      triangles[static_cast<size_t>(f)].m_nIndices[k] = static_cast<DWORD>(mesh.faces(f, k));
  if (NMR::lib3mf_meshobject_setgeometry(object.get(), vertices.data(),
                                         static_cast<DWORD>(vertices.size()), triangles.data(),
                                         static_cast<DWORD>(triangles.size())) != LIB3MF_OK)
    return failed(lastError(object.get()));
  if (NMR::lib3mf_model_addbuilditem(model.get(), object.get(), nullptr, item.out()) != LIB3MF_OK ||
      NMR::lib3mf_model_querywriter(model.get(), "3mf", writer.out()) != LIB3MF_OK)
    return failed(lastError(model.get()));
  AtomicOutputPath out(path);
  if (NMR::lib3mf_writer_writetofileutf8(writer.get(), out.temporary().c_str()) != LIB3MF_OK)
    return failed(lastError(writer.get()));
  return out.commit();
}

}  // namespace exofit::io::detail
