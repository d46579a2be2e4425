// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/threemf_assembly.h"

#include <Model/COM/NMR_DLLInterfaces.h>
#include <fmt/format.h>

#include <limits>

#include "exofit/core/atomic_file.h"

namespace exofit::io {

namespace {

// Releases a lib3mf handle when it goes out of scope.
struct Handle {
  NMR::PLib3MFBase* p = nullptr;
  ~Handle() {
    if (p) NMR::lib3mf_release(p);
  }
};

Status check(LIB3MFRESULT result, const std::filesystem::path& path, const char* step) {
  if (result == LIB3MF_OK) return {};
  return fail(ErrorCode::OutputWriteFailed,
              fmt::format("{}: lib3mf failed to {} (code {:#x})", path.string(), step,
                          static_cast<unsigned>(result)));
}

}  // namespace

Status writeAssembly3mf(const std::filesystem::path& path, const std::vector<AssemblyPart>& parts) {
  if (parts.empty()) return fail(ErrorCode::InvalidArgument, "an assembly needs at least one part");
  for (const AssemblyPart& part : parts)
    if (!part.mesh || part.mesh->empty() ||
        part.mesh->vertexCount() > std::numeric_limits<std::uint32_t>::max())
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("assembly part '{}' has no usable mesh", part.name));
  NMR::PLib3MFModel* model = nullptr;
  if (Status s = check(NMR::lib3mf_createmodel(&model), path, "create a model"); !s) return s;
  Handle modelHandle{model};
  if (Status s =
          check(NMR::lib3mf_model_setunit(model, NMR::MODELUNIT_MILLIMETER), path, "set the unit");
      !s)
    return s;
  for (const AssemblyPart& part : parts) {
    NMR::PLib3MFModelMeshObject* object = nullptr;
    if (Status s = check(NMR::lib3mf_model_addmeshobject(model, &object), path, "add an object");
        !s)
      return s;
    Handle objectHandle{object};
    if (Status s = check(NMR::lib3mf_object_setnameutf8(object, part.name.c_str()), path,
                         "name an object");
        !s)
      return s;
    const Mesh& m = *part.mesh;
    std::vector<NMR::MODELMESHVERTEX> vertices(static_cast<std::size_t>(m.vertexCount()));
    for (Eigen::Index i = 0; i < m.vertexCount(); ++i)
      for (int k = 0; k < 3; ++k)
        vertices[std::size_t(i)].m_fPosition[k] = static_cast<float>(m.vertices(i, k));
    std::vector<NMR::MODELMESHTRIANGLE> triangles(static_cast<std::size_t>(m.faceCount()));
    for (Eigen::Index f = 0; f < m.faceCount(); ++f)
      for (int k = 0; k < 3; ++k)
        triangles[std::size_t(f)].m_nIndices[k] = static_cast<DWORD>(m.faces(f, k));
    if (Status s = check(NMR::lib3mf_meshobject_setgeometry(
                             object, vertices.data(), static_cast<DWORD>(vertices.size()),
                             triangles.data(), static_cast<DWORD>(triangles.size())),
                         path, "store a mesh");
        !s)
      return s;
    // 3MF build items apply x' = M·x with M's 3×3 block and the translation in column 3.
    NMR::MODELTRANSFORM transform;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        transform.m_fFields[r][c] = static_cast<float>(part.placement.linear()(r, c));
      transform.m_fFields[r][3] = static_cast<float>(part.placement.translation()(r));
    }
    NMR::PLib3MFModelBuildItem* item = nullptr;
    if (Status s = check(NMR::lib3mf_model_addbuilditem(model, object, &transform, &item), path,
                         "place an object");
        !s)
      return s;
    Handle itemHandle{item};
  }
  NMR::PLib3MFModelWriter* writer = nullptr;
  if (Status s = check(NMR::lib3mf_model_querywriter(model, "3mf", &writer), path, "make a writer");
      !s)
    return s;
  Handle writerHandle{writer};
  AtomicOutputPath out(path);
  if (Status s = check(NMR::lib3mf_writer_writetofileutf8(writer, out.temporary().string().c_str()),
                       path, "write the file");
      !s)
    return s;
  return out.commit();
}

}  // namespace exofit::io
