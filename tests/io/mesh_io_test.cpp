// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing meshes: round trips through every format, independent readers of what
// exofit writes, welding, units and the validation report on defect-named fixtures.
#include "exofit/io/mesh_io.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <zip.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <regex>

#include "exofit/io/file_hash.h"
#include "gltf_test_writer.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;

// A closed body-sized surface: a sphere of 1800 mm diameter.
Mesh bodySphere() { return test::uvSphere(900.0, 24, 48); }

void expectSameSurface(const Mesh& expected, const Mesh& actual, double relative) {
  EXPECT_EQ(actual.vertexCount(), expected.vertexCount());
  EXPECT_EQ(actual.faceCount(), expected.faceCount());
  const Eigen::AlignedBox3d a = boundingBox(expected.vertices), b = boundingBox(actual.vertices);
  const double scale = a.diagonal().norm();
  EXPECT_LT((a.min() - b.min()).norm(), relative * scale);
  EXPECT_LT((a.max() - b.max()).norm(), relative * scale);
  EXPECT_NEAR(surfaceArea(actual), surfaceArea(expected), relative * surfaceArea(expected));
}

// Read options with one field changed (g++ 12 warns when designated initialisers skip fields).
MeshReadOptions withReader(MeshReader reader) {
  MeshReadOptions o;
  o.reader = reader;
  return o;
}
MeshReadOptions withManifold(bool requireManifold) {
  MeshReadOptions o;
  o.requireManifold = requireManifold;
  return o;
}
MeshReadOptions withoutBodySize() {
  MeshReadOptions o;
  o.requireBodySize = false;
  return o;
}

Result<LoadedMesh> writeAndRead(const fs::path& path, const Mesh& mesh,
                                const MeshReadOptions& options = {}) {
  if (auto st = writeMesh(path, mesh); !st) return std::unexpected(st.error());
  return readMesh(path, options);
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, SameCountsBoundingBoxAndArea) {
  test::TempDir dir("exofit_io_roundtrip");
  const Mesh sphere = bodySphere();
  const fs::path path = dir / ("sphere." + GetParam());
  const auto loaded = writeAndRead(path, sphere);
  ASSERT_TRUE(loaded) << loaded.error().message;
  expectSameSurface(sphere, loaded->mesh, 1e-6);
  EXPECT_EQ(loaded->units.unit, LengthUnit::Millimetre);
  EXPECT_TRUE(loaded->report.closed);
  EXPECT_EQ(loaded->report.eulerCharacteristic, 2);
  ASSERT_TRUE(loaded->report.volumeMm3);
  EXPECT_NEAR(*loaded->report.volumeMm3, signedVolume(sphere), 1e-6 * signedVolume(sphere));
}

INSTANTIATE_TEST_SUITE_P(EveryWriteFormat, RoundTrip,
                         ::testing::Values("stl", "ply", "obj", "off", "3mf"));

TEST(ReadMesh, StlIsWeldedAndReportsTheMergedCorners) {
  test::TempDir dir("exofit_io_weld");
  const Mesh sphere = bodySphere();
  const auto loaded = writeAndRead(dir / "sphere.stl", sphere);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->encoding, "binary");
  EXPECT_EQ(loaded->weldedVertices, 3 * sphere.faceCount() - sphere.vertexCount());
}

TEST(ReadMesh, StreamingStlReaderAndAssimpGiveTheSameMesh) {
  test::TempDir dir("exofit_io_readers");
  const fs::path path = dir / "sphere.stl";
  ASSERT_TRUE(writeMesh(path, bodySphere()));
  const auto fast = readMesh(path);
  const auto library = readMesh(path, withReader(MeshReader::Assimp));
  ASSERT_TRUE(fast) << fast.error().message;
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(fast->mesh.vertices, library->mesh.vertices);
  EXPECT_EQ(fast->mesh.faces, library->mesh.faces);
  EXPECT_EQ(fast->weldedVertices, library->weldedVertices);
}

void expectSameReading(const fs::path& path) {
  const auto fast = readMesh(path, withManifold(false));
  MeshReadOptions libraryOptions = withManifold(false);
  libraryOptions.reader = MeshReader::Assimp;
  const auto library = readMesh(path, libraryOptions);
  ASSERT_TRUE(fast) << fast.error().message;
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(fast->encoding, library->encoding);
  EXPECT_EQ(fast->mesh.vertices, library->mesh.vertices) << path;
  EXPECT_EQ(fast->mesh.colors, library->mesh.colors) << path;
  // Same triangles in the same order and orientation; assimp's ear clipping may start a
  // triangle at another of its corners, so each is compared from its smallest index.
  auto canonical = [](const Faces& faces) {
    Faces out = faces;
    for (Eigen::Index f = 0; f < out.rows(); ++f) {
      Eigen::Index first;
      out.row(f).minCoeff(&first);
      for (int k = 0; k < 3; ++k) out(f, k) = faces(f, (first + k) % 3);
    }
    return out;
  };
  EXPECT_EQ(canonical(fast->mesh.faces), canonical(library->mesh.faces)) << path;
}

// A binary PLY written by hand: 8 vertices with normals, a colour and a list property, quads
// (one concave), an extra element, in either byte order.
std::string handWrittenPly(bool bigEndian) {
  std::string out =
      std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\nelement vertex 8\nproperty double x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nproperty list uchar short tags\n"
      "element face 6\nproperty uchar flags\nproperty list uchar uint vertex_indices\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  auto put = [&](auto value) {
    char b[sizeof value];
    std::memcpy(b, &value, sizeof value);
    if (bigEndian) std::reverse(b, b + sizeof value);
    out.append(b, sizeof value);
  };
  // Box 500 × 400 × 600 with the top face's corner 6 pushed inwards: a concave quad.
  const double v[8][3] = {{0, 0, 0},   {500, 0, 0},   {500, 400, 0},   {0, 400, 0},
                          {0, 0, 600}, {500, 0, 600}, {250, 200, 600}, {0, 400, 600}};
  for (int i = 0; i < 8; ++i) {
    put(v[i][0]);
    put(static_cast<float>(v[i][1]));
    put(static_cast<float>(v[i][2]));
    put(0.5f);
    for (uint8_t c : {static_cast<uint8_t>(10 * i), uint8_t{200}, uint8_t{7}}) put(c);
    put(uint8_t{2});
    put(int16_t{1});
    put(int16_t{-1});
  }
  const uint32_t quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                {2, 3, 7, 6}, {1, 2, 6, 5}, {3, 0, 4, 7}};
  for (const auto& q : quads) {
    put(uint8_t{0});
    put(uint8_t{4});
    for (uint32_t i : q) put(i);
  }
  put(int32_t{0});
  put(int32_t{1});
  return out;
}

TEST(ReadMesh, BinaryPlyReaderAgreesWithAssimpOnEveryLayout) {
  test::TempDir dir("exofit_io_plyreaders");
  Mesh sphere = bodySphere();
  ASSERT_TRUE(writeMesh(dir / "sphere.ply", sphere));
  expectSameReading(dir / "sphere.ply");
  sphere.colors.resize(sphere.vertexCount(), 3);
  for (Eigen::Index i = 0; i < sphere.vertexCount(); ++i)
    sphere.colors.row(i) << static_cast<unsigned char>(i % 251), 3, 99;
  ASSERT_TRUE(writeMesh(dir / "coloured.ply", sphere));
  expectSameReading(dir / "coloured.ply");
  test::writeBytes(dir / "little.ply", handWrittenPly(false));
  test::writeBytes(dir / "big.ply", handWrittenPly(true));
  expectSameReading(dir / "little.ply");
  expectSameReading(dir / "big.ply");
  const auto little = readMesh(dir / "little.ply", withManifold(false));
  const auto big = readMesh(dir / "big.ply", withManifold(false));
  ASSERT_TRUE(little && big);
  EXPECT_EQ(little->mesh.vertices, big->mesh.vertices);
  EXPECT_EQ(little->mesh.faces, big->mesh.faces);
  EXPECT_EQ(little->mesh.faceCount(), 12);
  EXPECT_TRUE(little->report.closed);
  EXPECT_EQ(little->report.degenerateFaces, 0);  // the concave quad is split at its dent
  EXPECT_EQ(little->mesh.colors(3, 0), 30);
}

TEST(ReadMesh, PlyPolygonsBeyondQuadsAreTriangulatedByAssimp) {
  test::TempDir dir("exofit_io_pentagon");
  // A pentagonal prism: two pentagons and five quads.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\n"
      "property float y\nproperty float z\nelement face 7\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < 5; ++k) {
      const float xyz[3] = {static_cast<float>(400 * std::cos(2 * M_PI * k / 5)),
                            static_cast<float>(400 * std::sin(2 * M_PI * k / 5)),
                            static_cast<float>(600 * ring)};
      ply.append(reinterpret_cast<const char*>(xyz), 12);
    }
  auto face = [&](std::vector<int32_t> idx) {
    ply.push_back(static_cast<char>(idx.size()));
    for (int32_t i : idx) ply.append(reinterpret_cast<const char*>(&i), 4);
  };
  face({4, 3, 2, 1, 0});
  face({5, 6, 7, 8, 9});
  for (int k = 0; k < 5; ++k) face({k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k});
  test::writeBytes(dir / "prism.ply", ply);
  const auto m = readMesh(dir / "prism.ply");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->mesh.faceCount(), 2 * 3 + 5 * 2);
  EXPECT_TRUE(m->report.closed);
  EXPECT_TRUE(m->report.orientationConsistent);
}

TEST(ReadMesh, ReadingTwiceGivesIdenticalMeshes) {
  test::TempDir dir("exofit_io_determinism");
  for (const char* ext : {"stl", "ply", "obj", "off", "3mf"}) {
    const fs::path path = dir / (std::string("sphere.") + ext);
    ASSERT_TRUE(writeMesh(path, bodySphere()));
    const auto a = readMesh(path), b = readMesh(path);
    ASSERT_TRUE(a && b) << ext;
    EXPECT_EQ(a->mesh.vertices, b->mesh.vertices) << ext;
    EXPECT_EQ(a->mesh.faces, b->mesh.faces) << ext;
  }
}

TEST(ReadMesh, NeverModifiesItsInput) {
  test::TempDir dir("exofit_io_readonly");
  for (const char* ext : {"stl", "ply", "obj", "off", "3mf"}) {
    const fs::path path = dir / (std::string("sphere.") + ext);
    ASSERT_TRUE(writeMesh(path, bodySphere()));
    const auto before = sha256File(path);
    const auto mtime = fs::last_write_time(path);
    ASSERT_TRUE(readMesh(path));
    EXPECT_EQ(*sha256File(path), *before) << ext;
    EXPECT_EQ(fs::last_write_time(path), mtime) << ext;
  }
}

// ---- welding -----------------------------------------------------------------------------------

std::string binaryStl(const std::vector<std::array<std::array<float, 3>, 3>>& triangles) {
  std::string out(80, '\0');
  const auto n = static_cast<uint32_t>(triangles.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : triangles) {
    out.append(12, '\0');
    for (const auto& p : t) out.append(reinterpret_cast<const char*>(p.data()), 12);
    out.append(2, '\0');
  }
  return out;
}

// A body-sized tetrahedron as STL triangles, one corner optionally nudged by one float ULP.
std::vector<std::array<std::array<float, 3>, 3>> tetraTriangles(bool nudge, bool negativeZero) {
  const Mesh t = test::tetrahedron();
  std::vector<std::array<std::array<float, 3>, 3>> tris;
  for (Eigen::Index f = 0; f < t.faceCount(); ++f) {
    std::array<std::array<float, 3>, 3> tri;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        tri[k][c] = static_cast<float>(500.0 * t.vertices(t.faces(f, k), c));
    tris.push_back(tri);
  }
  if (nudge) tris[3][0][0] = std::nextafter(tris[3][0][0], 1e9f);  // vertex (500,0,0), 1 ULP off
  if (negativeZero) tris[2][0][1] = -0.0f;                         // vertex (0,0,0) as (0,−0,0)
  return tris;
}

TEST(Welding, MergesOnlyBitIdenticalPositionsAndTreatsSignedZerosAsOne) {
  test::TempDir dir("exofit_io_exactweld");
  for (MeshReader reader : {MeshReader::Auto, MeshReader::Assimp}) {
    const fs::path exact = dir / "exact.stl", nudged = dir / "nudged.stl";
    test::writeBytes(exact, binaryStl(tetraTriangles(false, true)));
    test::writeBytes(nudged, binaryStl(tetraTriangles(true, false)));
    const MeshReadOptions options{.units = LengthUnit::Millimetre,
                                  .requireManifold = false,
                                  .requireBodySize = true,
                                  .reader = reader};
    const auto a = readMesh(exact, options);
    ASSERT_TRUE(a) << a.error().message;
    EXPECT_EQ(a->mesh.vertexCount(), 4);
    EXPECT_EQ(a->weldedVertices, 8);
    EXPECT_TRUE(a->report.closed);
    const auto b = readMesh(nudged, options);
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b->mesh.vertexCount(), 5);    // the nudged corner stays a vertex of its own
    EXPECT_EQ(b->report.boundaryEdges, 4);  // its face's two edges there, and their old partners
  }
}

TEST(Welding, GltfCornerCopiesAreJoinedAndItsMetresBecomeMillimetres) {
  test::TempDir dir("exofit_io_gltf");
  const Mesh sphere = bodySphere();
  Mesh metres = sphere;
  metres.vertices /= 1000.0;
  for (auto layout :
       {test::GltfLayout::Glb, test::GltfLayout::EmbeddedBase64, test::GltfLayout::ExternalBin}) {
    const fs::path path = dir / (layout == test::GltfLayout::Glb ? "s.glb" : "s.gltf");
    test::writeGltfForTest(path, metres,
                           {.layout = layout, .translation = {0, 0, 0}, .splitCorners = true});
    const auto loaded = readMesh(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    expectSameSurface(sphere, loaded->mesh, 1e-6);
    EXPECT_EQ(loaded->weldedVertices, 3 * sphere.faceCount() - sphere.vertexCount());
    EXPECT_EQ(loaded->unitSource, UnitSource::File);
    EXPECT_EQ(loaded->units.unit, LengthUnit::Metre);
    EXPECT_TRUE(loaded->report.closed);
  }
}

TEST(ReadMesh, GltfNodeTranslationIsApplied) {
  test::TempDir dir("exofit_io_gltf_node");
  Mesh metres = bodySphere();
  metres.vertices /= 1000.0;
  const fs::path path = dir / "moved.glb";
  test::writeGltfForTest(path, metres,
                         {.layout = test::GltfLayout::Glb, .translation = {0.1, -0.2, 0.3}});
  const auto loaded = readMesh(path);
  ASSERT_TRUE(loaded) << loaded.error().message;
  const Eigen::Vector3d centre = boundingBox(loaded->mesh.vertices).center();
  EXPECT_LT((centre - Eigen::Vector3d(100, -200, 300)).norm(), 1e-3);
}

// ---- files exofit writes, read by other readers -------------------------------------------------

TEST(WriteMesh, AssimpReadsEveryTextAndBinaryFormatExofitWrites) {
  test::TempDir dir("exofit_io_assimp_reads");
  const Mesh sphere = bodySphere();
  for (const char* ext : {"stl", "ply", "obj", "off"}) {
    const fs::path path = dir / (std::string("sphere.") + ext);
    ASSERT_TRUE(writeMesh(path, sphere));
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), 0);
    ASSERT_NE(scene, nullptr) << ext << ": " << importer.GetErrorString();
    ASSERT_EQ(scene->mNumMeshes, 1u) << ext;
    EXPECT_EQ(scene->mMeshes[0]->mNumFaces, static_cast<unsigned>(sphere.faceCount())) << ext;
    const aiVector3D p = scene->mMeshes[0]->mVertices[scene->mMeshes[0]->mFaces[0].mIndices[0]];
    EXPECT_NEAR(p.z, 900.0f, 1e-3) << ext;  // the first face starts at the north pole
  }
}

TEST(WriteMesh, BinaryStlHeaderDoesNotStartWithSolid) {
  test::TempDir dir("exofit_io_stlheader");
  ASSERT_TRUE(writeMesh(dir / "a.stl", bodySphere()));
  EXPECT_NE(test::readBytes(dir / "a.stl").substr(0, 5), "solid");
}

TEST(WriteMesh, PlyCarriesPerVertexColour) {
  test::TempDir dir("exofit_io_colour");
  Mesh sphere = bodySphere();
  sphere.colors.resize(sphere.vertexCount(), 3);
  for (Eigen::Index v = 0; v < sphere.vertexCount(); ++v)
    sphere.colors.row(v) << static_cast<unsigned char>(v % 256), 17,
        static_cast<unsigned char>(255 - v % 256);
  const auto loaded = writeAndRead(dir / "coloured.ply", sphere);
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded->mesh.colors.rows(), sphere.vertexCount());
  EXPECT_EQ(loaded->mesh.colors, sphere.colors);
  EXPECT_NE(test::readBytes(dir / "coloured.ply").find("property uchar red"), std::string::npos);
}

// The XML of a 3MF package, read with libzip: independent of lib3mf, which wrote it.
std::string modelXml(const fs::path& path) {
  int err = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &err);
  if (!archive) return {};
  std::string xml;
  zip_stat_t st;
  if (zip_stat(archive, "3D/3dmodel.model", 0, &st) == 0) {
    zip_file_t* f = zip_fopen(archive, "3D/3dmodel.model", 0);
    xml.resize(st.size);
    if (f) {
      zip_fread(f, xml.data(), st.size);
      zip_fclose(f);
    }
  }
  zip_close(archive);
  return xml;
}

TEST(WriteMesh, ThreeMfDeclaresMillimetresAndHoldsTheCoordinatesAnIndependentReaderSees) {
  test::TempDir dir("exofit_io_3mf");
  const Mesh sphere = bodySphere();
  ASSERT_TRUE(writeMesh(dir / "sphere.3mf", sphere));
  const std::string xml = modelXml(dir / "sphere.3mf");
  ASSERT_FALSE(xml.empty());
  const std::regex modelTag(R"re(<model[^>]*\sunit="([a-z]+)")re");
  std::smatch unit;
  ASSERT_TRUE(std::regex_search(xml, unit, modelTag));
  EXPECT_EQ(unit[1], "millimeter");
  const std::regex vertexTag(R"re(<vertex\s+x="([^"]+)"\s+y="([^"]+)"\s+z="([^"]+)")re");
  Eigen::Index count = 0;
  double worst = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), vertexTag);
       it != std::sregex_iterator(); ++it, ++count) {
    ASSERT_LT(count, sphere.vertexCount());
    const Eigen::Vector3d p(std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]));
    worst = std::max(worst, (p - sphere.vertices.row(count).transpose()).norm());
  }
  EXPECT_EQ(count, sphere.vertexCount());
  EXPECT_LT(worst, 1e-3);  // float precision at 900 mm
  const std::regex triangleTag(R"(<triangle\s)");
  EXPECT_EQ(std::distance(std::sregex_iterator(xml.begin(), xml.end(), triangleTag),
                          std::sregex_iterator()),
            sphere.faceCount());
}

TEST(WriteMesh, MeshInMetresNamesMetresInEveryHeaderAndReadsBackInMillimetres) {
  test::TempDir dir("exofit_io_write_metres");
  const Mesh sphere = bodySphere();
  Mesh metres = sphere;
  metres.vertices /= 1000.0;
  for (const std::string ext : {".stl", ".ply", ".obj", ".3mf", ".off"}) {
    const fs::path path = dir / ("m" + ext);
    ASSERT_TRUE(writeMesh(path, metres, LengthUnit::Metre)) << ext;
    if (ext == ".3mf") {
      EXPECT_NE(modelXml(path).find("unit=\"meter\""), std::string::npos);
    } else if (ext != ".off") {  // OFF has no place for a comment
      const std::string head = test::readBytes(path).substr(0, 80);
      EXPECT_NE(head.find("units m"), std::string::npos) << ext << ": " << head;
      EXPECT_EQ(head.find("units mm"), std::string::npos) << ext << ": " << head;
    }
    const auto loaded = readMesh(path);
    ASSERT_TRUE(loaded) << ext << ": " << loaded.error().message;
    EXPECT_EQ(loaded->units.unit, LengthUnit::Metre) << ext;
    ASSERT_EQ(loaded->mesh.vertexCount(), sphere.vertexCount()) << ext;
    EXPECT_LT(
        (loaded->mesh.vertices.colwise().maxCoeff() - sphere.vertices.colwise().maxCoeff()).norm(),
        0.05)
        << ext;
  }
  // 3MF has no decimetre: those coordinates go out as millimetres.
  Mesh decimetres = sphere;
  decimetres.vertices /= 100.0;
  ASSERT_TRUE(writeMesh(dir / "dm.3mf", decimetres, LengthUnit::Decimetre));
  EXPECT_NE(modelXml(dir / "dm.3mf").find("unit=\"millimeter\""), std::string::npos);
  const auto dm = readMesh(dir / "dm.3mf");
  ASSERT_TRUE(dm) << dm.error().message;
  EXPECT_LT((dm->mesh.vertices.colwise().maxCoeff() - sphere.vertices.colwise().maxCoeff()).norm(),
            1e-3);
}

// ---- 3MF written by someone else ----------------------------------------------------------------

void writeZip(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& files) {
  int err = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(archive, nullptr);
  for (const auto& [name, content] : files) {
    zip_source_t* src = zip_source_buffer(archive, content.data(), content.size(), 0);
    ASSERT_GE(zip_file_add(archive, name.c_str(), src, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(archive), 0);
}

void writeThreeMf(const fs::path& path, const std::string& unit, const std::string& transform) {
  const std::string types =
      R"(<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types"><Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/><Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>)";
  const std::string rels =
      R"(<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships"><Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>)";
  // A tetrahedron of 100 units with outward faces.
  const std::string model =
      R"(<?xml version="1.0" encoding="UTF-8"?><model unit=")" + unit +
      R"(" xml:lang="en-US" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"><resources><object id="1" type="model"><mesh><vertices><vertex x="0" y="0" z="0"/><vertex x="100" y="0" z="0"/><vertex x="0" y="100" z="0"/><vertex x="0" y="0" z="100"/></vertices><triangles><triangle v1="0" v2="2" v3="1"/><triangle v1="0" v2="1" v3="3"/><triangle v1="0" v2="3" v3="2"/><triangle v1="1" v2="2" v3="3"/></triangles></mesh></object></resources><build><item objectid="1" transform=")" +
      transform + R"("/></build></model>)";
  writeZip(path,
           {{"[Content_Types].xml", types}, {"_rels/.rels", rels}, {"3D/3dmodel.model", model}});
}

TEST(ReadMesh, ThreeMfBuildTransformAndDeclaredUnitAreApplied) {
  test::TempDir dir("exofit_io_3mf_foreign");
  const fs::path path = dir / "tetra.3mf";
  // 3MF applies p' = p·M: this rotates +x onto +y (90° about z) and then translates.
  writeThreeMf(path, "centimeter", "0 1 0 -1 0 0 0 0 1 10 20 30");
  const auto loaded = readMesh(path);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->unitSource, UnitSource::File);
  EXPECT_EQ(loaded->units.unit, LengthUnit::Centimetre);
  ASSERT_EQ(loaded->mesh.vertexCount(), 4);
  EXPECT_LT((loaded->mesh.vertices.row(1) - Eigen::RowVector3d(100, 1200, 300)).norm(), 1e-3);
  EXPECT_LT((loaded->mesh.vertices.row(2) - Eigen::RowVector3d(-900, 200, 300)).norm(), 1e-3);
  ASSERT_TRUE(loaded->report.volumeMm3);
  EXPECT_NEAR(*loaded->report.volumeMm3, 1e9 / 6.0, 1.0);  // rotation keeps the orientation
}

TEST(ReadMesh, ThreeMfUnitThatFitsNoBodyIsOverruledByTheBodySizeGuess) {
  test::TempDir dir("exofit_io_3mf_wrongunit");
  const fs::path path = dir / "tetra.3mf";
  writeThreeMf(path, "meter", "1 0 0 0 1 0 0 0 1 0 0 0");  // 100 m: no body
  const auto loaded = readMesh(path);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->unitSource, UnitSource::Inferred);
  EXPECT_EQ(loaded->units.unit, LengthUnit::Centimetre);
  ASSERT_TRUE(loaded->declaredUnit);
  EXPECT_EQ(*loaded->declaredUnit, LengthUnit::Metre);
}

// ---- units -------------------------------------------------------------------------------------

TEST(Units, BodySizedMeshesInMetresCentimetresDecimetresAndMillimetresComeOutInMillimetres) {
  test::TempDir dir("exofit_io_units");
  const Mesh sphere = bodySphere();
  for (LengthUnit unit :
       {LengthUnit::Metre, LengthUnit::Centimetre, LengthUnit::Decimetre, LengthUnit::Millimetre}) {
    Mesh inUnit = sphere;
    inUnit.vertices /= millimetresPer(unit);
    for (const char* ext : {"ply", "stl", "obj"}) {
      const fs::path path = dir / (std::string(unitName(unit)) + "." + ext);
      const auto loaded = writeAndRead(path, inUnit);
      ASSERT_TRUE(loaded) << loaded.error().message;
      EXPECT_EQ(loaded->units.unit, unit) << path;
      EXPECT_TRUE(loaded->units.inferred);
      EXPECT_EQ(loaded->unitSource, UnitSource::Inferred);
      expectSameSurface(sphere, loaded->mesh, 1e-6);
    }
  }
}

TEST(Units, OptionOverridesTheGuess) {
  test::TempDir dir("exofit_io_units_option");
  const auto loaded = writeAndRead(dir / "s.ply", bodySphere(), {.units = LengthUnit::Centimetre});
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->unitSource, UnitSource::Option);
  EXPECT_FALSE(loaded->units.inferred);
  EXPECT_NEAR(boundingBox(loaded->mesh.vertices).sizes().maxCoeff(), 18000.0, 1e-2);
}

TEST(Units, ExtentThatFitsNoBodyIsRefusedUnlessBodySizeIsWaived) {
  test::TempDir dir("exofit_io_units_none");
  for (double radius : {14.0, 3000.0}) {  // 28 and 6000 file units: no unit gives 300–2600 mm
    const fs::path path = dir / "odd.ply";
    ASSERT_TRUE(writeMesh(path, test::uvSphere(radius, 12, 24)));
    const auto refused = readMesh(path);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::UnitsUndetermined);
    EXPECT_TRUE(refused.error().message.starts_with(path.string() + ": "));
    const auto kept = readMesh(path, withoutBodySize());
    ASSERT_TRUE(kept) << kept.error().message;
    EXPECT_EQ(kept->unitSource, UnitSource::Assumed);
    EXPECT_EQ(kept->units.unit, LengthUnit::Millimetre);
  }
}

// ---- validation report on defect-named fixtures ------------------------------------------------

Result<LoadedMesh> readFixture(std::string_view name, bool requireManifold = true) {
  return readMesh(test::fixture(name), withManifold(requireManifold));
}

TEST(ValidationReport, HoleIsOneLoopWithItsPerimeter) {
  const auto m = readFixture("box_with_hole.obj");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_FALSE(m->report.closed);
  EXPECT_EQ(m->report.boundaryEdges, 3);
  ASSERT_EQ(m->report.boundaryLoops.size(), 1u);
  EXPECT_EQ(m->report.boundaryLoops[0].edgeCount, 3);
  EXPECT_NEAR(m->report.boundaryLoops[0].lengthMm, 400 + 300 + 500, 1e-9);
  EXPECT_FALSE(m->report.volumeMm3);
}

TEST(ValidationReport, FlippedFaceBreaksOrientationOnItsThreeEdges) {
  const auto m = readFixture("flipped_face.obj");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->report.closed);
  EXPECT_FALSE(m->report.orientationConsistent);
  EXPECT_EQ(m->report.inconsistentEdges, 3);
  EXPECT_FALSE(m->report.volumeMm3);
}

TEST(ValidationReport, ThreeFacesOnOneEdgeIsRefusedOrReported) {
  const auto refused = readFixture("three_faces_on_one_edge.obj");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::NonManifoldInput);
  const auto m = readFixture("three_faces_on_one_edge.obj", false);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->report.nonManifoldEdges, 1);
  EXPECT_EQ(m->report.boundaryEdges, 2);
  EXPECT_FALSE(m->report.closed);
}

TEST(ValidationReport, TwoShellsTouchingAtAVertexArePinched) {
  const auto m = readFixture("two_shells_touching_at_vertex.obj");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->report.nonManifoldVertices, 1);
  EXPECT_EQ(m->report.nonManifoldEdges, 0);
  EXPECT_EQ(m->report.components, 1);
  EXPECT_TRUE(m->report.closed);
  EXPECT_EQ(m->report.eulerCharacteristic, 3);
  ASSERT_TRUE(m->report.volumeMm3);
  EXPECT_NEAR(*m->report.volumeMm3, 2 * 400.0 * 400.0 * 400.0 / 6.0, 1e-3);
}

TEST(ValidationReport, DuplicateFaceIsCounted) {
  const auto m = readFixture("duplicate_face.obj", false);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->report.duplicateFaces, 1);
  EXPECT_EQ(m->report.nonManifoldEdges, 3);  // its edges now carry three faces each
}

TEST(ValidationReport, CleanBoxHasExactAreaAndVolume) {
  test::TempDir dir("exofit_io_box");
  const auto m = writeAndRead(dir / "box.ply", test::box(400, 300, 500));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->report.closed);
  EXPECT_EQ(m->report.degenerateFaces + m->report.duplicateFaces + m->report.nonManifoldVertices,
            0);
  EXPECT_NEAR(m->report.surfaceAreaMm2, 2 * (400 * 300 + 300 * 500 + 400 * 500), 1e-6);
  ASSERT_TRUE(m->report.volumeMm3);
  EXPECT_NEAR(*m->report.volumeMm3, 400.0 * 300 * 500, 1e-3);
}

TEST(ReadMesh, BinaryStlWhoseHeaderStartsWithSolidIsReadAsBinary) {
  const auto m = readMesh(test::fixture("binary_header_starts_with_solid.stl"));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->encoding, "binary");
  EXPECT_EQ(m->mesh.vertexCount(), 8);
  EXPECT_TRUE(m->report.closed);
}

TEST(ReadMesh, PolygonsAreTriangulated) {
  test::TempDir dir("exofit_io_quads");
  const fs::path path = dir / "cube.ply";
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
      "property double z\nelement face 6\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const char* v : {"0 0 0", "500 0 0", "500 500 0", "0 500 0", "0 0 500", "500 0 500",
                        "500 500 500", "0 500 500"})
    ply += std::string(v) + "\n";
  ply += "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 3 0 4 7\n";
  test::writeBytes(path, ply);
  const auto m = readMesh(path);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->mesh.faceCount(), 12);
  EXPECT_TRUE(m->report.closed);
  EXPECT_NEAR(*m->report.volumeMm3, 125e6, 1e-3);
}

// ---- real data (skipped when ../shared/data is absent) -----------------------------------------

TEST(RealData, MakeHumanPlyInMetresWithQuads) {
  const fs::path path =
      fs::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08-posed-samples" / "m_avg.ply";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  const auto m = readMesh(path);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->units.unit, LengthUnit::Metre);
  EXPECT_EQ(m->mesh.vertexCount(), 13380);
  EXPECT_EQ(m->mesh.faceCount(), 2 * 13378);                            // quads
  EXPECT_NEAR(boundingBox(m->mesh.vertices).sizes().y(), 1730.0, 5.0);  // stature 1.730 m
}

TEST(RealData, MakeHumanQuadsAreSplitAsAssimpSplitsThem) {
  const fs::path path =
      fs::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08-posed-samples" / "f_avg_pose_c.ply";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  expectSameReading(path);
}

TEST(RealData, MakeHumanBaseObjIsInDecimetres) {
  const fs::path path = fs::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08" / "3dobjs" / "base.obj";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  const auto m = readMesh(path, withManifold(false));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->units.unit, LengthUnit::Decimetre);
}

// ---- writing
// -------------------------------------------------------------------------------------

TEST(WriteMesh, RefusesWhatCannotBeWrittenWithNamedErrors) {
  test::TempDir dir("exofit_io_write_errors");
  EXPECT_EQ(writeMesh(dir / "a.glb", bodySphere()).error().code, ErrorCode::UnsupportedFormat);
  EXPECT_EQ(writeMesh(dir / "a.dat", bodySphere()).error().code, ErrorCode::UnsupportedFormat);
  EXPECT_EQ(writeMesh(dir / "a.stl", Mesh{}).error().code, ErrorCode::InvalidArgument);
  Mesh bad = test::box(1, 1, 1);
  bad.faces(3, 1) = 8;
  EXPECT_EQ(writeMesh(dir / "a.ply", bad).error().code, ErrorCode::InvalidArgument);
  bad = test::box(1, 1, 1);
  bad.vertices(2, 0) = std::nan("");
  EXPECT_EQ(writeMesh(dir / "a.obj", bad).error().code, ErrorCode::InvalidArgument);
  for (const char* ext : {"stl", "3mf"}) {
    const auto r = writeMesh(dir / "missing" / (std::string("a.") + ext), bodySphere());
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::OutputWriteFailed) << ext;
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));  // nothing half-written left behind
}

TEST(WriteMesh, ReplacesAnExistingFileAtomically) {
  test::TempDir dir("exofit_io_replace");
  const fs::path path = dir / "a.3mf";
  ASSERT_TRUE(writeMesh(path, test::box(400, 300, 500)));
  ASSERT_TRUE(writeMesh(path, bodySphere()));
  const auto m = readMesh(path);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->mesh.vertexCount(), bodySphere().vertexCount());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace exofit::io
