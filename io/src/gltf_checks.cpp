// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 and GLB structure checks (declared in format_checks.h): containers, buffers, views,
// accessors and every triangle index, before assimp reads the file.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>

#include "file_access.h"
#include "format_checks.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

std::unexpected<Error> failAt(ErrorCode code, const fs::path& path, std::string_view what) {
  return fail(code, fmt::format("{}: {}", path.string(), what));
}

uint32_t le32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = std::byteswap(v);
  return v;
}

}  // namespace

namespace {

size_t componentSize(int componentType) {
  switch (componentType) {
    case 5120:  // BYTE
    case 5121:  // UNSIGNED_BYTE
      return 1;
    case 5122:  // SHORT
    case 5123:  // UNSIGNED_SHORT
      return 2;
    case 5125:  // UNSIGNED_INT
    case 5126:  // FLOAT
      return 4;
    default:
      return 0;
  }
}

size_t componentCount(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

uint64_t jsonUnsigned(const nlohmann::json& object, const char* key, uint64_t fallback) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned()) return fallback;
  return it->get<uint64_t>();
}

std::string base64Decode(std::string_view data) {
  std::string out;
  out.reserve(data.size() * 3 / 4);
  uint32_t acc = 0;
  int bits = 0;
  for (char c : data) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+' || c == '-')
      v = 62;
    else if (c == '/' || c == '_')
      v = 63;
    else
      continue;  // padding and whitespace
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

// glTF readers drop triangles whose indices point past the POSITION accessor instead of
// failing (assimp 5.2 does), so every index is checked here.
Status checkGltfIndices(const fs::path& path, const nlohmann::json& doc,
                        const std::vector<std::string>& buffers) {
  if (!doc.contains("accessors") || !doc["accessors"].is_array()) return {};
  const nlohmann::json& accessors = doc["accessors"];
  auto accessorAt = [&](const nlohmann::json& ref) -> const nlohmann::json* {
    if (!ref.is_number_unsigned() || ref.get<uint64_t>() >= accessors.size()) return nullptr;
    return &accessors[ref.get<size_t>()];
  };
  for (size_t m = 0; m < doc["meshes"].size(); ++m) {
    const nlohmann::json& mesh = doc["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
      return failAt(ErrorCode::MalformedFile, path,
                    fmt::format("glTF mesh {} has no primitives", m));
    for (size_t p = 0; p < mesh["primitives"].size(); ++p) {
      const nlohmann::json& prim = mesh["primitives"][p];
      const std::string where = fmt::format("glTF mesh {} primitive {}", m, p);
      if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object() ||
          !prim["attributes"].contains("POSITION"))
        return failAt(ErrorCode::MalformedFile, path, where + " has no POSITION attribute");
      const nlohmann::json* positions = accessorAt(prim["attributes"]["POSITION"]);
      if (!positions)
        return failAt(ErrorCode::MalformedFile, path, where + " names a missing accessor");
      const uint64_t vertexCount = jsonUnsigned(*positions, "count", 0);
      if (!prim.contains("indices")) continue;
      const nlohmann::json* indices = accessorAt(prim["indices"]);
      if (!indices)
        return failAt(ErrorCode::MalformedFile, path, where + " names a missing index accessor");
      const int type = static_cast<int>(jsonUnsigned(*indices, "componentType", 0));
      if (type != 5121 && type != 5123 && type != 5125)
        return failAt(ErrorCode::MalformedFile, path,
                      where + " has indices that are not unsigned integers");
      if (!indices->contains("bufferView")) continue;
      const nlohmann::json& view = doc["bufferViews"][jsonUnsigned(*indices, "bufferView", 0)];
      const std::string& bytes = buffers[jsonUnsigned(view, "buffer", 0)];
      const size_t size = componentSize(type);
      const uint64_t stride = std::max<uint64_t>(size, jsonUnsigned(view, "byteStride", size));
      const uint64_t start =
          jsonUnsigned(view, "byteOffset", 0) + jsonUnsigned(*indices, "byteOffset", 0);
      const uint64_t count = jsonUnsigned(*indices, "count", 0);
      for (uint64_t i = 0; i < count; ++i) {
        const uint64_t at = start + i * stride;
        if (at + size > bytes.size())
          return failAt(ErrorCode::TruncatedFile, path, where + ": indices run past the buffer");
        uint32_t value = 0;
        std::memcpy(&value, bytes.data() + at, size);  // little endian, as glTF stores it
        if constexpr (std::endian::native == std::endian::big)
          value = std::byteswap(value) >> (8 * (4 - size));
        if (value >= vertexCount)
          return failAt(ErrorCode::IndexOutOfRange, path,
                        fmt::format("{}: index {} at position {} is out of range ({} vertices)",
                                    where, value, i, vertexCount));
      }
    }
  }
  return {};
}

Status checkGltfDocument(const fs::path& path, std::string_view jsonText,
                         std::optional<std::string_view> glbBin) {
  const nlohmann::json doc = nlohmann::json::parse(jsonText, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object())
    return failAt(ErrorCode::MalformedFile, path, "glTF JSON is not valid JSON");
  const auto asset = doc.find("asset");
  if (asset == doc.end() || !asset->is_object() || !asset->contains("version") ||
      !(*asset)["version"].is_string())
    return failAt(ErrorCode::MalformedFile, path, "glTF JSON has no asset.version");
  const std::string version = (*asset)["version"].get<std::string>();
  if (!version.starts_with("2."))
    return failAt(ErrorCode::UnsupportedFormat, path,
                  fmt::format("glTF version {}; exofit reads glTF 2.0", version));
  auto malformed = [&](std::string what) { return failAt(ErrorCode::MalformedFile, path, what); };
  std::vector<uint64_t> bufferSizes;
  std::vector<std::string> bufferData;
  if (doc.contains("buffers")) {
    if (!doc["buffers"].is_array()) return malformed("glTF 'buffers' is not an array");
    for (size_t i = 0; i < doc["buffers"].size(); ++i) {
      const nlohmann::json& b = doc["buffers"][i];
      if (!b.is_object()) return malformed(fmt::format("glTF buffer {} is not an object", i));
      const uint64_t length = jsonUnsigned(b, "byteLength", UINT64_MAX);
      if (length == UINT64_MAX)
        return malformed(fmt::format("glTF buffer {} has no byteLength", i));
      std::string data;
      if (!b.contains("uri")) {
        if (i != 0 || !glbBin)
          return malformed(fmt::format("glTF buffer {} has no uri and no GLB binary chunk", i));
        data = *glbBin;
      } else {
        if (!b["uri"].is_string())
          return malformed(fmt::format("glTF buffer {} uri is not a string", i));
        const std::string uri = b["uri"].get<std::string>();
        if (uri.starts_with("data:")) {
          const size_t comma = uri.find(',');
          if (comma == std::string::npos || uri.find(";base64") > comma)
            return malformed(fmt::format("glTF buffer {} has a data uri that is not base64", i));
          data = base64Decode(std::string_view(uri).substr(comma + 1));
        } else {
          const fs::path external = path.parent_path() / uri;
          std::error_code ec;
          if (!fs::is_regular_file(external, ec))
            return failAt(ErrorCode::FileNotFound, path,
                          fmt::format("buffer '{}' that the glTF references does not exist", uri));
          auto bytes = readWholeFile(external);
          if (!bytes) return std::unexpected(bytes.error());
          data = std::move(*bytes);
        }
      }
      if (data.size() < length)
        return failAt(
            ErrorCode::TruncatedFile, path,
            fmt::format("glTF buffer {} holds {} bytes, {} declared", i, data.size(), length));
      bufferSizes.push_back(length);
      bufferData.push_back(std::move(data));
    }
  }
  std::vector<uint64_t> viewSizes;
  if (doc.contains("bufferViews")) {
    if (!doc["bufferViews"].is_array()) return malformed("glTF 'bufferViews' is not an array");
    for (size_t i = 0; i < doc["bufferViews"].size(); ++i) {
      const nlohmann::json& v = doc["bufferViews"][i];
      const uint64_t buffer = v.is_object() ? jsonUnsigned(v, "buffer", UINT64_MAX) : UINT64_MAX;
      const uint64_t offset = v.is_object() ? jsonUnsigned(v, "byteOffset", 0) : 0;
      const uint64_t length =
          v.is_object() ? jsonUnsigned(v, "byteLength", UINT64_MAX) : UINT64_MAX;
      if (buffer >= bufferSizes.size() || length == UINT64_MAX || offset > bufferSizes[buffer] ||
          length > bufferSizes[buffer] - offset)
        return malformed(fmt::format("glTF bufferView {} lies outside its buffer", i));
      viewSizes.push_back(length);
    }
  }
  if (doc.contains("accessors")) {
    if (!doc["accessors"].is_array()) return malformed("glTF 'accessors' is not an array");
    for (size_t i = 0; i < doc["accessors"].size(); ++i) {
      const nlohmann::json& a = doc["accessors"][i];
      if (!a.is_object() || !a.contains("type") || !a["type"].is_string())
        return malformed(fmt::format("glTF accessor {} has no type", i));
      const size_t element = componentSize(static_cast<int>(jsonUnsigned(a, "componentType", 0))) *
                             componentCount(a["type"].get<std::string>());
      const uint64_t count = jsonUnsigned(a, "count", UINT64_MAX);
      if (element == 0 || count == UINT64_MAX)
        return malformed(fmt::format("glTF accessor {} has an invalid type or count", i));
      if (!a.contains("bufferView")) continue;  // all zeros (or sparse): nothing to read
      const uint64_t view = jsonUnsigned(a, "bufferView", UINT64_MAX);
      if (view >= viewSizes.size())
        return malformed(fmt::format("glTF accessor {} names a missing bufferView", i));
      const uint64_t offset = jsonUnsigned(a, "byteOffset", 0);
      uint64_t stride = element;
      if (doc["bufferViews"][view].contains("byteStride"))
        stride = std::max<uint64_t>(element,
                                    jsonUnsigned(doc["bufferViews"][view], "byteStride", element));
      const uint64_t need = count == 0 ? 0 : offset + (count - 1) * stride + element;
      if (count > viewSizes[view] || need > viewSizes[view])
        return malformed(fmt::format("glTF accessor {} reads past the end of its bufferView", i));
    }
  }
  if (!doc.contains("meshes") || !doc["meshes"].is_array() || doc["meshes"].empty())
    return failAt(ErrorCode::EmptyFile, path, "glTF holds no meshes");
  return checkGltfIndices(path, doc, bufferData);
}

}  // namespace

Status checkGltf(const fs::path& path, MeshFormat format, uint64_t fileSize) {
  auto bytes = readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  const std::string& b = *bytes;
  if (format == MeshFormat::Gltf) return checkGltfDocument(path, b, std::nullopt);
  if (b.size() < 12)
    return failAt(ErrorCode::TruncatedFile, path,
                  fmt::format("{} bytes is shorter than the 12-byte GLB header", b.size()));
  if (b.compare(0, 4, "glTF") != 0)
    return failAt(ErrorCode::MalformedFile, path, "does not start with the GLB magic 'glTF'");
  const uint32_t version = le32(b.data() + 4);
  if (version != 2)
    return failAt(ErrorCode::UnsupportedFormat, path,
                  fmt::format("GLB version {}; exofit reads glTF 2.0", version));
  const uint32_t length = le32(b.data() + 8);
  if (length > fileSize)
    return failAt(
        ErrorCode::TruncatedFile, path,
        fmt::format("GLB header declares {} bytes but the file holds {}", length, fileSize));
  if (length < 20) return failAt(ErrorCode::MalformedFile, path, "GLB has no JSON chunk");
  const uint32_t jsonLength = le32(b.data() + 12);
  if (b.compare(16, 4, "JSON") != 0)
    return failAt(ErrorCode::MalformedFile, path, "GLB's first chunk is not JSON");
  if (jsonLength > length - 20)
    return failAt(ErrorCode::TruncatedFile, path, "GLB ends inside its JSON chunk");
  std::optional<std::string_view> bin;
  const uint64_t binHeader = 20 + static_cast<uint64_t>(jsonLength);
  if (binHeader + 8 <= length) {
    const uint32_t binLength = le32(b.data() + binHeader);
    if (b.compare(binHeader + 4, 4, std::string_view("BIN\0", 4)) == 0) {
      if (binLength > length - binHeader - 8)
        return failAt(ErrorCode::TruncatedFile, path, "GLB ends inside its binary chunk");
      bin = std::string_view(b).substr(binHeader + 8, binLength);
    }
  }
  return checkGltfDocument(path, std::string_view(b).substr(20, jsonLength), bin);
}

}  // namespace exofit::io::detail
