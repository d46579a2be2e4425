// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input at the door: every defect gets its exact error code and one line that starts with
// the file's path; damaged and random files never crash or hang the readers.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <random>

#include "exofit/io/mesh_io.h"
#include "gltf_test_writer.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;

void expectNamedError(const fs::path& path, const Result<LoadedMesh>& result, ErrorCode code) {
  ASSERT_FALSE(result.has_value()) << path << " was accepted";
  EXPECT_EQ(errorCodeName(result.error().code), errorCodeName(code))
      << path << ": " << result.error().message;
  EXPECT_TRUE(result.error().message.starts_with(path.string() + ": ")) << result.error().message;
  EXPECT_EQ(result.error().message.find('\n'), std::string::npos) << result.error().message;
}

struct BadFixture {
  const char* name;
  ErrorCode code;
};

void PrintTo(const BadFixture& f, std::ostream* os) { *os << f.name; }

class BadFixtureTest : public ::testing::TestWithParam<BadFixture> {};

TEST_P(BadFixtureTest, IsRefusedWithItsExactCode) {
  const fs::path path = test::fixture(GetParam().name);
  ASSERT_TRUE(fs::exists(path)) << path;
  expectNamedError(path, readMesh(path), GetParam().code);
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, BadFixtureTest,
    ::testing::Values(BadFixture{"zero_bytes.stl", ErrorCode::EmptyFile},
                      BadFixture{"whitespace_only.obj", ErrorCode::EmptyFile},
                      BadFixture{"no_facets.stl", ErrorCode::EmptyFile},
                      BadFixture{"truncated_binary.stl", ErrorCode::TruncatedFile},
                      BadFixture{"triangle_count_exceeds_size.stl", ErrorCode::TruncatedFile},
                      BadFixture{"truncated_ascii.stl", ErrorCode::TruncatedFile},
                      BadFixture{"facet_with_four_vertices.stl", ErrorCode::MalformedFile},
                      BadFixture{"nan_vertex_binary.stl", ErrorCode::NonFiniteValue},
                      BadFixture{"nan_vertex.ply", ErrorCode::NonFiniteValue},
                      BadFixture{"inf_vertex.obj", ErrorCode::NonFiniteValue},
                      BadFixture{"index_out_of_range.ply", ErrorCode::IndexOutOfRange},
                      BadFixture{"index_out_of_range_binary.ply", ErrorCode::IndexOutOfRange},
                      BadFixture{"index_out_of_range.obj", ErrorCode::IndexOutOfRange},
                      BadFixture{"index_out_of_range.off", ErrorCode::IndexOutOfRange},
                      BadFixture{"truncated_ascii.ply", ErrorCode::TruncatedFile},
                      BadFixture{"truncated_binary.ply", ErrorCode::TruncatedFile},
                      BadFixture{"vertex_count_exceeds_file.ply", ErrorCode::TruncatedFile},
                      BadFixture{"three_faces_on_one_edge.obj", ErrorCode::NonManifoldInput},
                      BadFixture{"three_vertices.obj", ErrorCode::TooFewElements},
                      BadFixture{"not_a_zip.3mf", ErrorCode::MalformedFile},
                      BadFixture{"box.unknownext", ErrorCode::UnsupportedFormat}),
    [](const auto& p) {
      std::string name = p.param.name;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(BadInput, MissingFileAndDirectory) {
  test::TempDir dir("exofit_io_bad_paths");
  expectNamedError(dir / "absent.stl", readMesh(dir / "absent.stl"), ErrorCode::FileNotFound);
  fs::create_directory(dir / "scan.stl");  // a folder that looks like a mesh
  expectNamedError(dir / "scan.stl", readMesh(dir / "scan.stl"), ErrorCode::NotARegularFile);
}

TEST(BadInput, UnreadableFile) {
  test::TempDir dir("exofit_io_unreadable");
  const fs::path path = dir / "locked.stl";
  fs::copy_file(test::fixture("binary_header_starts_with_solid.stl"), path);
  ::chmod(path.c_str(), 0);
  if (!test::runningAsRoot()) {
    expectNamedError(path, readMesh(path), ErrorCode::FileUnreadable);
    return;
  }
  // Root reads everything; check as the unprivileged user instead.
  const std::optional<int> code = test::runAsNobody([&] {
    const auto r = readMesh(path);
    if (r) return 0;
    if (!r.error().message.starts_with(path.string() + ": ")) return 1;
    return 10 + static_cast<int>(r.error().code);
  });
  if (!code) GTEST_SKIP() << "running as root and cannot switch to user nobody";
  EXPECT_EQ(*code, 10 + static_cast<int>(ErrorCode::FileUnreadable));
}

TEST(BadInput, SingleTriangleBinaryStlHasTooFewElements) {
  test::TempDir dir("exofit_io_one_triangle");
  Mesh tri;
  tri.vertices.resize(3, 3);
  tri.vertices << 0, 0, 0, 400, 0, 0, 0, 500, 0;
  tri.faces.resize(1, 3);
  tri.faces << 0, 1, 2;
  for (const char* ext : {"stl", "ply", "obj", "off", "3mf"}) {
    const fs::path path = dir / (std::string("triangle.") + ext);
    ASSERT_TRUE(writeMesh(path, tri));
    expectNamedError(path, readMesh(path), ErrorCode::TooFewElements);
  }
}

TEST(BadInput, NonFiniteCoordinatesInEveryFormat) {
  test::TempDir dir("exofit_io_nan");
  const std::string vertices = "0 0 0\n400 0 0\n0 500 0\nnan 0 500\n";
  test::writeBytes(dir / "a.off",
                   "OFF\n4 4 0\n" + vertices + "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  test::writeBytes(dir / "a.obj",
                   "v 0 0 0\nv 400 0 0\nv 0 500 0\nv inf 0 500\n"
                   "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  for (const char* name : {"a.off", "a.obj"})
    expectNamedError(dir / name, readMesh(dir / name), ErrorCode::NonFiniteValue);
}

TEST(BadInput, GltfDefects) {
  test::TempDir dir("exofit_io_gltf_bad");
  Mesh metres = test::uvSphere(0.9, 8, 16);
  test::writeGltfForTest(dir / "ok.glb", metres);
  const std::string glb = test::readBytes(dir / "ok.glb");
  test::writeBytes(dir / "truncated.glb", glb.substr(0, glb.size() - 100));
  expectNamedError(dir / "truncated.glb", readMesh(dir / "truncated.glb"),
                   ErrorCode::TruncatedFile);
  test::writeBytes(dir / "magic.glb", "glTX" + glb.substr(4));
  expectNamedError(dir / "magic.glb", readMesh(dir / "magic.glb"), ErrorCode::MalformedFile);
  test::writeGltfForTest(dir / "external.gltf", metres, {.layout = test::GltfLayout::ExternalBin});
  fs::remove(dir / "external.bin");
  expectNamedError(dir / "external.gltf", readMesh(dir / "external.gltf"), ErrorCode::FileNotFound);
  test::writeBytes(dir / "notjson.gltf", "{\"asset\": ");
  expectNamedError(dir / "notjson.gltf", readMesh(dir / "notjson.gltf"), ErrorCode::MalformedFile);
}

TEST(BadInput, OutOfRangeIndexInGlbIsRefused) {
  test::TempDir dir("exofit_io_glb_index");
  Mesh metres = test::uvSphere(0.9, 8, 16);
  metres.faces(5, 2) = static_cast<int>(metres.vertexCount()) + 40;
  test::writeGltfForTest(dir / "bad.glb", metres);
  expectNamedError(dir / "bad.glb", readMesh(dir / "bad.glb"), ErrorCode::IndexOutOfRange);
}

// ---- damaged copies of good files ---------------------------------------------------------------

bool isBadInputCode(ErrorCode code) { return exitCodeFor(code) == kExitBadInput; }

std::string asciiStl(const Mesh& m) {
  std::string s = "solid sphere\n";
  for (Eigen::Index f = 0; f < m.faceCount(); ++f) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k)
      s += "vertex " + std::to_string(m.vertices(m.faces(f, k), 0)) + " " +
           std::to_string(m.vertices(m.faces(f, k), 1)) + " " +
           std::to_string(m.vertices(m.faces(f, k), 2)) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid sphere\n";
}

std::string asciiPly(const Mesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.vertexCount()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.faceCount()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < m.vertexCount(); ++v)
    s += std::to_string(m.vertices(v, 0)) + " " + std::to_string(m.vertices(v, 1)) + " " +
         std::to_string(m.vertices(v, 2)) + "\n";
  for (Eigen::Index f = 0; f < m.faceCount(); ++f)
    s += "3 " + std::to_string(m.faces(f, 0)) + " " + std::to_string(m.faces(f, 1)) + " " +
         std::to_string(m.faces(f, 2)) + "\n";
  return s;
}

TEST(Robustness, EveryTruncationIsReadOrRefusedWithABadInputCode) {
  test::TempDir dir("exofit_io_truncations");
  const Mesh sphere = test::uvSphere(900.0, 8, 16);
  Mesh metres = sphere;
  metres.vertices /= 1000.0;
  struct Good {
    std::string name;
    bool binary;  // a binary container cannot lose bytes and stay valid
  };
  std::vector<Good> goods;
  for (const char* ext : {"stl", "ply", "obj", "off", "3mf"}) {
    ASSERT_TRUE(writeMesh(dir / (std::string("good.") + ext), sphere));
    goods.push_back({std::string("good.") + ext, std::string(ext) == "stl" ||
                                                     std::string(ext) == "ply" ||
                                                     std::string(ext) == "3mf"});
  }
  test::writeGltfForTest(dir / "good.glb", metres);
  goods.push_back({"good.glb", true});
  test::writeBytes(dir / "ascii.stl", asciiStl(sphere));
  goods.push_back({"ascii.stl", false});
  test::writeBytes(dir / "ascii.ply", asciiPly(sphere));
  goods.push_back({"ascii.ply", false});
  for (const Good& good : goods) {
    const std::string bytes = test::readBytes(dir / good.name);
    ASSERT_FALSE(bytes.empty()) << good.name;
    for (int step = 0; step < 48; ++step) {
      const size_t length = step < 40 ? bytes.size() * static_cast<size_t>(step) / 40
                                      : bytes.size() - static_cast<size_t>(48 - step);
      const fs::path cut = dir / ("cut_" + good.name);
      test::writeBytes(cut, std::string_view(bytes).substr(0, length));
      const auto r = readMesh(cut, {.units = std::nullopt, .requireManifold = false});
      if (r) {
        EXPECT_FALSE(good.binary) << good.name << " cut to " << length << " bytes was accepted";
        EXPECT_LE(r->mesh.faceCount(), sphere.faceCount());
        continue;
      }
      EXPECT_TRUE(isBadInputCode(r.error().code))
          << good.name << " @" << length << ": " << r.error().message;
      EXPECT_TRUE(r.error().message.starts_with(cut.string() + ": ")) << r.error().message;
    }
  }
}

TEST(Robustness, RandomBytesUnderEveryExtensionAreRefused) {
  test::TempDir dir("exofit_io_garbage");
  std::mt19937 rng(20240611);
  for (const char* ext : {"stl", "ply", "obj", "off", "3mf", "gltf", "glb"})
    for (size_t size : {1u, 83u, 84u, 134u, 600u, 5000u}) {
      std::string bytes(size, '\0');
      for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
      const fs::path path = dir / (std::string("noise.") + ext);
      test::writeBytes(path, bytes);
      const auto r = readMesh(path);
      ASSERT_FALSE(r) << ext << " " << size;
      EXPECT_TRUE(isBadInputCode(r.error().code)) << r.error().message;
    }
}

TEST(Robustness, PrefixesThatImitateOtherFormatsAreRefused) {
  test::TempDir dir("exofit_io_imitations");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"},
      {"b.stl", "solid x\nfacet normal a b c\n"},
      {"c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"},
      {"d.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1000000\n"
       "property list uchar int vertex_indices\nend_header\n"},
      {"e.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n0 0 0\n1 1 1\n3 0 1 x\n"},
      {"f.off", "OFF\n99999999 99999999 0\n0 0 0\n"},
      {"g.off", "OFF BINARY\n"},
      {"h.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"},
      {"i.obj", "v 0 0\nf 1 2 3\n"},
      {"j.obj", "# only a comment\n"},
      {"k.glb", std::string("glTF\x02\x00\x00\x00\xff\xff\xff\x7f", 12)},
      {"l.gltf", "{\"asset\":{\"version\":\"1.0\"}}"},
  };
  for (const auto& [name, bytes] : cases) {
    test::writeBytes(dir / name, bytes);
    const auto r = readMesh(dir / name);
    ASSERT_FALSE(r) << name;
    EXPECT_TRUE(isBadInputCode(r.error().code)) << name << ": " << r.error().message;
  }
}

}  // namespace
}  // namespace exofit::io
