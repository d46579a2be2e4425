// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/report_html.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "test_files.h"
#include "test_meshes.h"

namespace exofit::pipeline {
namespace {

// A small scene: a sphere as the pickable "scan", a box as a part, three landmarks, two axes.
ReportDocument syntheticReport() {
  ReportDocument d;
  d.title = "exofit design: synthetic <subject> & co";
  d.subtitle = "report writer test";
  d.statusText = "synthetic";
  Mesh sphere = test::uvSphere(150.0, 40, 80);
  d.meshes.push_back(ReportMesh{
      .name = "scan", .layer = "scan", .color = "#d9c3a5", .pickable = true, .mesh = sphere});
  Mesh part = test::box(60.0, 60.0, 60.0);
  part.vertices.col(0).array() += 200.0;
  d.meshes.push_back(
      ReportMesh{.name = "cuff", .layer = "parts", .color = "#4878a8", .mesh = part});
  d.markers = {{.name = "P1", .positionMm = {0, 150, 0}},
               {.name = "P7", .positionMm = {150, 0, 0}},
               {.name = "P8", .positionMm = {0, 0, 150}}};
  d.axes = {{.name = "A1", .pointMm = {0, 0, 0}, .direction = {0, 1, 0}},
            {.name = "A5", .pointMm = {0, 0, 0}, .direction = {1, 0, 0}}};
  d.hiddenLayers = {"workspace: human"};
  d.scanFromBody = Rigid3(Eigen::Translation3d(10.0, 20.0, 30.0));
  d.scanSha256 = std::string(64, 'a');
  ReportSection s{.id = "params", .heading = "Parameters </section>"};
  s.paragraphs = {"d1 <b>not bold</b>"};
  s.tables.push_back(ReportTable{.caption = "t", .header = {"a", "b"}, .rows = {{"1", "<2>"}}});
  s.images.push_back(ReportImage{.caption = "svg",
                                 .mimeType = "image/svg+xml",
                                 .bytes = "<svg xmlns='http://www.w3.org/2000/svg'/>"});
  d.sections.push_back(s);
  return d;
}

TEST(Base64, MatchesRfc4648Vectors) {
  EXPECT_EQ(base64Encode(""), "");
  EXPECT_EQ(base64Encode("f"), "Zg==");
  EXPECT_EQ(base64Encode("fo"), "Zm8=");
  EXPECT_EQ(base64Encode("foo"), "Zm9v");
  EXPECT_EQ(base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64Encode("foobar"), "Zm9vYmFy");
}

TEST(HtmlEscape, EscapesMarkup) { EXPECT_EQ(htmlEscape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;"); }

TEST(ReportHtml, IsOnePageWithItsDataTheViewerAndEscapedText) {
  const std::string html = reportHtml(syntheticReport());
  // Text is escaped; nothing refers to the network.
  EXPECT_NE(html.find("synthetic &lt;subject&gt; &amp; co"), std::string::npos);
  EXPECT_NE(html.find("d1 &lt;b&gt;not bold&lt;/b&gt;"), std::string::npos);
  // (three.js names XML namespaces in strings; nothing is loaded from anywhere.)
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "<script src", "<link"})
    EXPECT_EQ(html.find(remote), std::string::npos) << remote;
  // The viewer's data block parses as JSON and holds what was given.
  const std::string open = "<script type=\"application/json\" id=\"exofit-data\">";
  const size_t begin = html.find(open);
  ASSERT_NE(begin, std::string::npos);
  const size_t end = html.find("</script>", begin);
  const auto data =
      nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
  ASSERT_EQ(data["meshes"].size(), 2u);
  EXPECT_TRUE(data["meshes"][0]["pickable"].get<bool>());
  EXPECT_EQ(data["landmarks"].size(), 3u);
  EXPECT_EQ(data["overrideTemplate"]["schema"], "exofit.landmark_overrides");
  EXPECT_EQ(data["overrideTemplate"]["scan_sha256"], std::string(64, 'a'));
  EXPECT_DOUBLE_EQ(data["scanFromBody"][3].get<double>(), 10.0);  // row-major translation
  // Positions decode back to the mesh (float32, little-endian, base64).
  const std::string b64 = data["meshes"][1]["positions"];
  EXPECT_EQ(b64.size(), (static_cast<size_t>(8 * 3 * 4) + 2) / 3 * 4);
  // The bundled viewer (three.js) is in the page.
  EXPECT_NE(html.find("exofitViewer"), std::string::npos);
  EXPECT_GT(html.size(), 300'000u);
}

TEST(DecimateForView, KeepsTheShapeWithinTheFaceBudget) {
  const Mesh sphere = test::uvSphere(100.0, 200, 400);
  ASSERT_GT(sphere.faceCount(), 100'000);
  const Mesh small = decimateForView(sphere, 20'000);
  EXPECT_LE(small.faceCount(), 20'000);
  EXPECT_GT(small.faceCount(), 2'000);
  for (Eigen::Index i = 0; i < small.vertexCount(); ++i)
    EXPECT_NEAR(small.vertices.row(i).norm(), 100.0, 3.0);
  EXPECT_EQ(decimateForView(sphere, sphere.faceCount()).faceCount(), sphere.faceCount());
}

// Writes the synthetic report where the browser test (tests/browser) reads it, when asked.
TEST(ReportHtml, WritesTheBrowserTestFixture) {
  const char* target = std::getenv("EXOFIT_REPORT_FIXTURE");
  if (!target) GTEST_SKIP() << "EXOFIT_REPORT_FIXTURE not set (the browser test sets it)";
  ASSERT_TRUE(writeReportHtml(target, syntheticReport()));
  EXPECT_GT(std::filesystem::file_size(target), 300'000u);
}

}  // namespace
}  // namespace exofit::pipeline
