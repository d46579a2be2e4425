// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/anatomical_workspace.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "exofit/io/mocap_io.h"
#include "test_files.h"

namespace exofit::workspace {
namespace {

namespace fs = std::filesystem;
using test::kSharedData;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Rigid3 someLabFromBody() {
  return makeRigid(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix(),
      Eigen::Vector3d(812.0, -143.5, 977.0));
}

// An ISB-like thorax triangle in the body frame: A at the origin (IJ), B below and behind
// (mid PX–T8), C behind (mid IJ–C7). B→C is +z, the line BC → A is +y.
std::array<Eigen::Vector3d, 3> thoraxTriangleBody() {
  return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, -60, -200), Eigen::Vector3d(0, -60, 30)};
}

TEST(PlateFrame, RecoversTheBodyFrameFromLabMarkers) {
  const Rigid3 labFromBody = someLabFromBody();
  std::array<Eigen::Vector3d, 3> lab;
  for (int i = 0; i < 3; ++i) lab[i] = labFromBody * thoraxTriangleBody()[i];
  PlateDefinition plate{.markers = {"A", "B", "C"}};
  Result<Rigid3> bodyFromLab = plateFrame(lab, plate, Side::Right);
  ASSERT_TRUE(bodyFromLab) << bodyFromLab.error().message;
  EXPECT_TRUE((*bodyFromLab * labFromBody).matrix().isIdentity(1e-12));
  // The left arm's base frame is the mirror image: x toward the left.
  Result<Rigid3> left = plateFrame(lab, plate, Side::Left);
  ASSERT_TRUE(left);
  const Eigen::Vector3d p(10, 20, 30);
  EXPECT_TRUE((*left * (labFromBody * p)).isApprox(Eigen::Vector3d(-10, 20, 30), 1e-12));
  // The paper's plate: a triangle on the back with a top vertex, B→C lateral.
  PlateDefinition back{
      .markers = {"T", "L", "R"}, .alongBC = BodyAxis::PlusX, .towardA = BodyAxis::PlusZ};
  const std::array<Eigen::Vector3d, 3> backBody{
      Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(-43.3, 0, -25), Eigen::Vector3d(43.3, 0, -25)};
  for (int i = 0; i < 3; ++i) lab[i] = labFromBody * backBody[i];
  Result<Rigid3> fromBack = plateFrame(lab, back, Side::Right);
  ASSERT_TRUE(fromBack);
  EXPECT_TRUE((*fromBack * (labFromBody * p)).isApprox(p - backBody[0], 1e-12));
}

TEST(PlateFrame, OneMarkerUsesLabAxesAndOffsets) {
  PlateDefinition plate{.markers = {"STRN"},
                        .labX = BodyAxis::MinusY,
                        .labY = BodyAxis::PlusX,
                        .originOffsetMm = Eigen::Vector3d(0, 0, 5)};
  const std::array<Eigen::Vector3d, 1> origin{Eigen::Vector3d(100, 200, 300)};
  Result<Rigid3> f = plateFrame(origin, plate, Side::Right);
  ASSERT_TRUE(f);
  // Lab (1, 0, 0) from the origin is body −y; lab +Y is body +x; lab +Z is body +z.
  EXPECT_TRUE((*f * Eigen::Vector3d(101, 202, 303)).isApprox(Eigen::Vector3d(2, -1, -2), 1e-12));
}

TEST(PlateFrame, DegeneratePlatesAreNamed) {
  PlateDefinition plate{.markers = {"A", "B", "C"}};
  const std::array<Eigen::Vector3d, 3> line{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1),
                                            Eigen::Vector3d(0, 0, 2)};
  EXPECT_EQ(plateFrame(line, plate, Side::Right).error().code, ErrorCode::MissingData);
  PlateDefinition same{
      .markers = {"A", "B", "C"}, .alongBC = BodyAxis::PlusZ, .towardA = BodyAxis::MinusZ};
  EXPECT_EQ(plateFrame(thoraxTriangleBody(), same, Side::Right).error().code,
            ErrorCode::InvalidArgument);
}

TEST(Bracelet, MeanOfDiagonalMidpointsAndDropout) {
  const Eigen::Vector3d centre(10, 20, 30);
  std::array<Eigen::Vector3d, 4> w{
      centre + Eigen::Vector3d(20, 0, 0), centre + Eigen::Vector3d(0, 20, 0),
      centre - Eigen::Vector3d(20, 0, 0), centre - Eigen::Vector3d(0, 20, 0)};
  auto [p, diagonals] = braceletPoint(w);
  EXPECT_EQ(diagonals, 2);
  EXPECT_TRUE(p.isApprox(centre));
  w[0].setConstant(kNaN);  // W1 lost: the W2–W4 diagonal remains
  std::tie(p, diagonals) = braceletPoint(w);
  EXPECT_EQ(diagonals, 1);
  EXPECT_TRUE(p.isApprox(centre));
  w[3].setConstant(kNaN);  // W1 and W4 lost: no complete diagonal
  std::tie(p, diagonals) = braceletPoint(w);
  EXPECT_EQ(diagonals, 0);
  EXPECT_FALSE(p.allFinite());
  const std::array<Eigen::Vector3d, 2> bar{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 4, 6)};
  EXPECT_TRUE(braceletPoint(bar).first.isApprox(Eigen::Vector3d(1, 2, 3)));
}

// A synthetic recording: plate and bracelet move rigidly together, with dropouts.
MarkerTrajectories syntheticRecording() {
  MarkerTrajectories t;
  t.labels = {"S:IJ", "S:PXT8", "S:C7IJ", "W1", "W2", "W3", "W4"};
  t.frameRateHz = 100.0;
  const int frames = 6;
  t.positionsMm.resize(frames, 3 * 7);
  const Eigen::Vector3d wristBody(250, 300, -100);
  for (int f = 0; f < frames; ++f) {
    const Rigid3 labFromBody =
        makeRigid(Eigen::AngleAxisd(0.1 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                  Eigen::Vector3d(500 + 10 * f, 100, 1000));
    const auto plate = thoraxTriangleBody();
    for (int m = 0; m < 3; ++m)
      t.positionsMm.row(f).segment<3>(3 * m) = (labFromBody * plate[m]).transpose();
    const Eigen::Vector3d offsets[4] = {{15, 0, 0}, {0, 15, 0}, {-15, 0, 0}, {0, -15, 0}};
    for (int m = 0; m < 4; ++m)
      t.positionsMm.row(f).segment<3>(3 * (3 + m)) =
          (labFromBody * (wristBody + offsets[m] + Eigen::Vector3d(0, 0, f))).transpose();
  }
  t.positionsMm.row(1).segment<3>(3 * 3).setConstant(kNaN);  // W1: one diagonal left
  t.positionsMm.row(2).segment<3>(3 * 1).setConstant(kNaN);  // plate marker lost
  t.positionsMm.row(3).segment<3>(3 * 4).setConstant(kNaN);  // W2 and W3: no diagonal
  t.positionsMm.row(3).segment<3>(3 * 5).setConstant(kNaN);
  return t;
}

TEST(AnatomicalCloud, ExpressesTheWristInThePlateFrameAndCountsSkips) {
  const MarkerTrajectories t = syntheticRecording();
  AnatomicalCloudOptions o{.plate = {.markers = {"IJ", "PXT8", "C7IJ"}},
                           .bracelet = {.markers = {"W1", "W2", "W3", "W4"}}};
  Result<AnatomicalCloud> c = computeAnatomicalCloud(t, o);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->framesTotal, 6);
  EXPECT_EQ(c->framesMissingPlate, 1);
  EXPECT_EQ(c->framesMissingBracelet, 1);
  EXPECT_EQ(c->framesOneDiagonal, 1);
  ASSERT_EQ(c->cloud.size(), 4);
  EXPECT_EQ(c->frames, (std::vector<Eigen::Index>{0, 1, 4, 5}));
  for (Eigen::Index i = 0; i < c->cloud.size(); ++i) {
    const double f = static_cast<double>(c->frames[static_cast<size_t>(i)]);
    EXPECT_TRUE(
        c->cloud.points.row(i).transpose().isApprox(Eigen::Vector3d(250, 300, -100 + f), 1e-9));
  }
  EXPECT_NEAR(c->plateDistortionMm, 0.0, 1e-9);
  EXPECT_NEAR(c->diagonalGapMaxMm, 0.0, 1e-9);
}

TEST(AnatomicalCloud, NamesWhatIsMissing) {
  const MarkerTrajectories t = syntheticRecording();
  AnatomicalCloudOptions o{.plate = {.markers = {"IJ", "PXT8", "NOPE"}},
                           .bracelet = {.markers = {"W1", "W2", "W3", "W4"}}};
  Result<AnatomicalCloud> c = computeAnatomicalCloud(t, o);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::MissingData);
  EXPECT_NE(c.error().message.find("NOPE"), std::string::npos);
  o.plate.markers = {"IJ", "PXT8"};
  EXPECT_EQ(computeAnatomicalCloud(t, o).error().code, ErrorCode::InvalidArgument);
  o.plate.markers = {"IJ", "PXT8", "C7IJ"};
  o.bracelet.markers = {"W1", "W2", "W3"};
  EXPECT_EQ(computeAnatomicalCloud(t, o).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(findMarkerSetPreset("nope").error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(detectMarkerSetPreset(t, Side::Right).error().code, ErrorCode::MissingData);
}

Result<AnatomicalCloud> cloudOf(const fs::path& file, Side side = Side::Right) {
  Result<io::LoadedMocap> m = io::readMocap(file);
  if (!m) return std::unexpected(m.error());
  Result<MarkerSetPreset> preset = detectMarkerSetPreset(m->trajectories, side);
  if (!preset) return std::unexpected(preset.error());
  return computeAnatomicalCloud(m->trajectories, preset->options);
}

TEST(AnatomicalCloud, PyomecaC3dAndCsvGiveTheSameCloudWithDropouts) {
  const fs::path dir = kSharedData / "pyomeca-irsst-upperlimb";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  Result<AnatomicalCloud> a = cloudOf(dir / "markers_analogs.c3d");
  Result<AnatomicalCloud> b = cloudOf(dir / "markers.csv");
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(a->framesTotal, 580);
  EXPECT_EQ(a->framesOneDiagonal, 29);  // STYLu missing in 29 frames
  EXPECT_EQ(a->cloud.size() + a->framesMissingPlate + a->framesMissingBracelet, 580);
  ASSERT_EQ(a->cloud.size(), b->cloud.size());
  EXPECT_LT((a->cloud.points - b->cloud.points).cwiseAbs().maxCoeff(), 1e-2);
  // The wrist of a standing adult handling a box: within arm's reach of the sternum.
  EXPECT_LT(a->cloud.points.rowwise().norm().maxCoeff(), 800.0);
  EXPECT_GT(a->diagonalGapMeanMm, 0.0);
}

TEST(AnatomicalCloud, Seth2019ElbowDistancesArePreserved) {
  const fs::path file = kSharedData / "thoracoscapular-seth2019-trc" / "ABD01.trc";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found at " << file;
  Result<io::LoadedMocap> m = io::readMocap(file);
  ASSERT_TRUE(m);
  Result<AnatomicalCloud> c = cloudOf(file);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->cloud.size(), m->trajectories.frameCount());
  // A rigid change of frame keeps each point's distance from the origin (ij = 0 in the file).
  const Eigen::Index elbow = *findMarker(m->trajectories, "centelbow");
  for (Eigen::Index i = 0; i < c->cloud.size(); i += 50)
    EXPECT_NEAR(c->cloud.points.row(i).norm(), m->trajectories.position(i, elbow).norm(), 1e-9);
  // The elbow hangs below the jugular notch at rest (first frame).
  EXPECT_LT(c->cloud.points(0, 2), -150.0);
}

TEST(AnatomicalCloud, UeAdlBothArmsInTheirBaseFrames) {
  const fs::path dir = kSharedData / "ue-adl-database" / "trials";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  Result<AnatomicalCloud> right = cloudOf(dir / "ADL001FR1.csv", Side::Right);
  Result<AnatomicalCloud> left = cloudOf(dir / "ADL001FL1.csv", Side::Left);
  ASSERT_TRUE(right) << right.error().message;
  ASSERT_TRUE(left) << left.error().message;
  EXPECT_EQ(right->cloud.size(), 339);
  // Reaching forward: the forearm cluster ends in front of the sternum and, in each arm's base
  // frame, lateral toward that arm (+x).
  for (const AnatomicalCloud* c : {&*right, &*left}) {
    EXPECT_GT(c->cloud.points.col(1).maxCoeff(), 150.0);
    EXPECT_GT(c->cloud.points.col(0).mean(), 0.0);
  }
}

TEST(AnatomicalCloud, EzcTestFilesWithTheirPresets) {
  const fs::path dir = kSharedData / "ezc3d-testfiles";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  Result<AnatomicalCloud> pig = cloudOf(dir / "read_NOTworking2.c3d");
  ASSERT_TRUE(pig) << pig.error().message;
  EXPECT_GT(pig->cloud.size(), 600);
  Result<io::LoadedMocap> q = io::readMocap(dir / "Qualisys.c3d");
  ASSERT_TRUE(q);
  Result<MarkerSetPreset> preset = detectMarkerSetPreset(q->trajectories, Side::Right);
  ASSERT_TRUE(preset) << preset.error().message;
  EXPECT_EQ(preset->name, "qualisys-right");
  Result<AnatomicalCloud> c = computeAnatomicalCloud(q->trajectories, preset->options);
  ASSERT_TRUE(c) << c.error().message;
  // Walking: the trunk moves 2.5 m through the lab, the wrist stays within reach of it.
  EXPECT_LT(c->cloud.points.rowwise().norm().maxCoeff(), 900.0);
}

}  // namespace
}  // namespace exofit::workspace
