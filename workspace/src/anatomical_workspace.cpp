// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/anatomical_workspace.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace exofit::workspace {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d unitOf(BodyAxis axis) {
  switch (axis) {
    case BodyAxis::PlusX:
      return Eigen::Vector3d::UnitX();
    case BodyAxis::MinusX:
      return -Eigen::Vector3d::UnitX();
    case BodyAxis::PlusY:
      return Eigen::Vector3d::UnitY();
    case BodyAxis::MinusY:
      return -Eigen::Vector3d::UnitY();
    case BodyAxis::PlusZ:
      return Eigen::Vector3d::UnitZ();
    case BodyAxis::MinusZ:
      return -Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitX();
}

// The rotation taking the orthonormal lab directions (u, v) onto the body axes (a, b).
Result<Eigen::Matrix3d> bodyFromLabRotation(const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                            BodyAxis a, BodyAxis b) {
  const Eigen::Vector3d ea = unitOf(a), eb = unitOf(b);
  if (std::abs(ea.dot(eb)) > 0.5)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("plate axes {} and {} are not perpendicular; name two different body "
                            "axes (e.g. +z,+y)",
                            bodyAxisName(a), bodyAxisName(b)));
  Eigen::Matrix3d body, lab;
  body << ea, eb, ea.cross(eb);
  lab << u, v, u.cross(v);
  return Eigen::Matrix3d(body * lab.transpose());
}

Eigen::Vector3d midpoint(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return 0.5 * (a + b);
}

struct MarkerIndices {
  std::vector<Eigen::Index> plate, bracelet;
};

Result<MarkerIndices> resolve(const MarkerTrajectories& t, const AnatomicalCloudOptions& o) {
  MarkerIndices ix;
  for (const std::string& name : o.plate.markers) {
    Result<Eigen::Index> i = findMarker(t, name);
    if (!i) return std::unexpected(withContext(i.error(), "plate"));
    ix.plate.push_back(*i);
  }
  for (const std::string& name : o.bracelet.markers) {
    Result<Eigen::Index> i = findMarker(t, name);
    if (!i) return std::unexpected(withContext(i.error(), "bracelet"));
    ix.bracelet.push_back(*i);
  }
  return ix;
}

Status checkDefinition(const AnatomicalCloudOptions& o) {
  const size_t p = o.plate.markers.size(), b = o.bracelet.markers.size();
  if (p != 3 && p != 1)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("the plate needs 3 markers (a triangle) or 1 (an origin on lab "
                            "axes), got {}",
                            p));
  if (b != 4 && b != 2 && b != 1)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("the bracelet needs 4 markers (two diagonals), 2 (one diagonal) or "
                            "1, got {}",
                            b));
  return {};
}

}  // namespace

std::string_view bodyAxisName(BodyAxis axis) {
  switch (axis) {
    case BodyAxis::PlusX:
      return "+x";
    case BodyAxis::MinusX:
      return "-x";
    case BodyAxis::PlusY:
      return "+y";
    case BodyAxis::MinusY:
      return "-y";
    case BodyAxis::PlusZ:
      return "+z";
    case BodyAxis::MinusZ:
      return "-z";
  }
  return "?";
}

std::optional<BodyAxis> parseBodyAxis(std::string_view text) {
  for (BodyAxis a : {BodyAxis::PlusX, BodyAxis::MinusX, BodyAxis::PlusY, BodyAxis::MinusY,
                     BodyAxis::PlusZ, BodyAxis::MinusZ}) {
    const std::string_view name = bodyAxisName(a);
    if (text == name || (text.size() == 1 && name[0] == '+' && (text[0] | 0x20) == name[1]) ||
        (text.size() == 2 && text[0] == name[0] && (text[1] | 0x20) == name[1]))
      return a;
  }
  return std::nullopt;
}

Result<Rigid3> plateFrame(std::span<const Eigen::Vector3d> m, const PlateDefinition& plate,
                          Side side) {
  Eigen::Matrix3d rotation;
  if (m.size() == 3) {
    // [PM18] §4: the plate's triangle fixes the reference frame of the kinematic chain.
    const Eigen::Vector3d bc = m[2] - m[1];
    const double length = bc.norm();
    if (!(length > 1e-9))
      return fail(ErrorCode::MissingData, "plate markers B and C coincide: no frame");
    const Eigen::Vector3d u = bc / length;
    Eigen::Vector3d v = (m[0] - m[1]) - (m[0] - m[1]).dot(u) * u;
    const double height = v.norm();
    if (!(height > 1e-6 * std::max(1.0, length)))
      return fail(ErrorCode::MissingData, "plate markers are collinear: no frame");
    v /= height;
    Result<Eigen::Matrix3d> r = bodyFromLabRotation(u, v, plate.alongBC, plate.towardA);
    if (!r) return std::unexpected(r.error());
    rotation = *r;
  } else if (m.size() == 1) {
    Result<Eigen::Matrix3d> r = bodyFromLabRotation(
        Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), plate.labX, plate.labY);
    if (!r) return std::unexpected(r.error());
    rotation = *r;
  } else {
    return fail(ErrorCode::InvalidArgument,
                fmt::format("a plate has 3 markers or 1, got {}", m.size()));
  }
  Rigid3 bodyFromLab = makeRigid(rotation, -rotation * m[0] - plate.originOffsetMm);
  if (side == Side::Left) {
    // The base frame of a left arm is the body frame mirrored (x lateral toward the arm).
    Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
    mirror.linear()(0, 0) = -1.0;
    bodyFromLab = mirror * bodyFromLab;
  }
  return bodyFromLab;
}

std::pair<Eigen::Vector3d, int> braceletPoint(std::span<const Eigen::Vector3d> w) {
  auto seen = [](const Eigen::Vector3d& p) { return p.allFinite(); };
  const Eigen::Vector3d none = Eigen::Vector3d::Constant(kNaN);
  if (w.size() == 1) return seen(w[0]) ? std::pair{w[0], 1} : std::pair{none, 0};
  if (w.size() == 2)
    return seen(w[0]) && seen(w[1]) ? std::pair{midpoint(w[0], w[1]), 1} : std::pair{none, 0};
  if (w.size() != 4) return {none, 0};
  // [PM18] §4: the virtual point is the mean of the midpoints of the two diagonals, so two
  // markers on one diagonal are enough.
  const bool d1 = seen(w[0]) && seen(w[2]), d2 = seen(w[1]) && seen(w[3]);
  if (d1 && d2) return {0.5 * (midpoint(w[0], w[2]) + midpoint(w[1], w[3])), 2};
  if (d1) return {midpoint(w[0], w[2]), 1};
  if (d2) return {midpoint(w[1], w[3]), 1};
  return {none, 0};
}

Result<AnatomicalCloud> computeAnatomicalCloud(const MarkerTrajectories& t,
                                               const AnatomicalCloudOptions& o) {
  if (Status s = checkDefinition(o); !s) return std::unexpected(s.error());
  Result<MarkerIndices> ix = resolve(t, o);
  if (!ix) return std::unexpected(ix.error());

  AnatomicalCloud out;
  out.framesTotal = t.frameCount();
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<double, 3>> sides;  // plate side lengths per used frame
  double gapSum = 0.0;
  Eigen::Index gapCount = 0;
  std::vector<Eigen::Vector3d> plate(ix->plate.size()), bracelet(ix->bracelet.size());
  for (Eigen::Index f = 0; f < t.frameCount(); ++f) {
    bool plateSeen = true;
    for (size_t k = 0; k < plate.size(); ++k) {
      plate[k] = t.position(f, ix->plate[k]);
      plateSeen = plateSeen && plate[k].allFinite();
    }
    if (!plateSeen) {
      ++out.framesMissingPlate;
      continue;
    }
    Result<Rigid3> baseFromLab = plateFrame(plate, o.plate, o.side);
    if (!baseFromLab) {
      if (baseFromLab.error().code != ErrorCode::MissingData)
        return std::unexpected(baseFromLab.error());
      ++out.framesMissingPlate;
      continue;
    }
    for (size_t k = 0; k < bracelet.size(); ++k) bracelet[k] = t.position(f, ix->bracelet[k]);
    const auto [pointLab, diagonals] = braceletPoint(bracelet);
    if (diagonals == 0) {
      ++out.framesMissingBracelet;
      continue;
    }
    if (bracelet.size() == 4 && diagonals == 1) ++out.framesOneDiagonal;
    if (bracelet.size() == 4 && diagonals == 2) {
      const double gap =
          (midpoint(bracelet[0], bracelet[2]) - midpoint(bracelet[1], bracelet[3])).norm();
      gapSum += gap;
      ++gapCount;
      out.diagonalGapMaxMm = std::max(out.diagonalGapMaxMm, gap);
    }
    if (plate.size() == 3)
      sides.push_back({(plate[0] - plate[1]).norm(), (plate[1] - plate[2]).norm(),
                       (plate[2] - plate[0]).norm()});
    points.push_back(*baseFromLab * pointLab);
    out.frames.push_back(f);
  }
  if (points.empty())
    return fail(ErrorCode::MissingData,
                fmt::format("no frame has the plate and a complete bracelet diagonal ({} frames: "
                            "{} without the plate, {} without the bracelet)",
                            out.framesTotal, out.framesMissingPlate, out.framesMissingBracelet));
  out.cloud.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    out.cloud.points.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  if (gapCount > 0) out.diagonalGapMeanMm = gapSum / static_cast<double>(gapCount);
  // A rigid plate keeps its side lengths: the largest change from the median says how far
  // the markers moved on the body (skin motion, a loose plate, a mislabelled marker).
  for (int k = 0; k < 3 && !sides.empty(); ++k) {
    std::vector<double> s(sides.size());
    for (size_t i = 0; i < sides.size(); ++i) s[i] = sides[i][static_cast<size_t>(k)];
    std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
    const double median = s[s.size() / 2];
    for (const auto& side : sides)
      out.plateDistortionMm =
          std::max(out.plateDistortionMm, std::abs(side[static_cast<size_t>(k)] - median));
  }
  return out;
}

std::span<const MarkerSetPreset> markerSetPresets() {
  using B = BodyAxis;
  auto triangle = [](std::string a, std::string b, std::string c) {
    PlateDefinition p;
    p.markers = {std::move(a), std::move(b), std::move(c)};
    p.alongBC = B::PlusZ;
    p.towardA = B::PlusY;
    return p;
  };
  static const std::vector<MarkerSetPreset> presets = [&] {
    PlateDefinition sternum;
    sternum.markers = {"STRN"};
    std::vector<MarkerSetPreset> p;
    p.push_back({"seth2019-right",
                 "Seth et al. 2019 thoracoscapular TRC: ISB thorax triangle (IJ; mid PX-T8 to mid "
                 "IJ-C7); the elbow centre is the tracked point (the data have no wrist marker)",
                 {triangle("ij", "centpxt8", "centijc7"), {{"centelbow"}}, Side::Right}});
    p.push_back(
        {"pyomeca-irsst-right",
         "pyomeca IRSST shoulder set: thorax triangle STER (IJ), T10 to T1; wrist "
         "'bracelet' STYLr, STYLr_up, STYLu, WRIST (diagonals STYLr-STYLu, "
         "STYLr_up-WRIST)",
         {triangle("STER", "T10", "T1"), {{"STYLr", "STYLr_up", "STYLu", "WRIST"}}, Side::Right}});
    p.push_back({"plug-in-gait-right",
                 "Plug-in Gait upper body: thorax triangle CLAV (IJ), T10 to C7; wrist bar "
                 "RWRA-RWRB (one diagonal, the wrist centre)",
                 {triangle("CLAV", "T10", "C7"), {{"RWRA", "RWRB"}}, Side::Right}});
    p.push_back({"plug-in-gait-left",
                 "Plug-in Gait upper body, left wrist bar LWRA-LWRB",
                 {triangle("CLAV", "T10", "C7"), {{"LWRA", "LWRB"}}, Side::Left}});
    p.push_back({"qualisys-right",
                 "Qualisys sports marker set: thorax triangle SNJ (IJ), TV8 to CV7; radial "
                 "styloid and ulnar head R_RSP-R_UHE (one diagonal, the wrist centre)",
                 {triangle("SNJ", "TV8", "CV7"), {{"R_RSP", "R_UHE"}}, Side::Right}});
    p.push_back({"qualisys-left",
                 "Qualisys sports marker set, left wrist L_RSP-L_UHE",
                 {triangle("SNJ", "TV8", "CV7"), {{"L_RSP", "L_UHE"}}, Side::Left}});
    p.push_back({"ue-adl-right",
                 "UE-ADL database (seated, lab axes follow the body): origin on the sternum "
                 "marker STRN, lab axes; the 4-marker forearm cluster RLAR1-4 as the bracelet "
                 "(diagonals 1-3 and 2-4, measured on the static trials)",
                 {sternum, {{"RLAR1", "RLAR2", "RLAR3", "RLAR4"}}, Side::Right}});
    p.push_back({"ue-adl-left",
                 "UE-ADL database, left forearm cluster LLAR1-4",
                 {sternum, {{"LLAR1", "LLAR2", "LLAR3", "LLAR4"}}, Side::Left}});
    return p;
  }();
  return presets;
}

Result<MarkerSetPreset> findMarkerSetPreset(std::string_view name) {
  std::string names;
  for (const MarkerSetPreset& p : markerSetPresets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + std::string(p.name);
  }
  return fail(ErrorCode::InvalidArgument,
              fmt::format("unknown marker-set preset '{}'; known: {}", name, names));
}

Result<MarkerSetPreset> detectMarkerSetPreset(const MarkerTrajectories& t, Side side) {
  for (const MarkerSetPreset& p : markerSetPresets()) {
    if (p.options.side != side) continue;
    bool all = true;
    for (const auto* list : {&p.options.plate.markers, &p.options.bracelet.markers})
      for (const std::string& m : *list) all = all && findMarker(t, m).has_value();
    if (all) return p;
  }
  std::string labels;
  for (size_t i = 0; i < t.labels.size() && i < 40; ++i) labels += (i ? ", " : "") + t.labels[i];
  return fail(ErrorCode::MissingData,
              fmt::format("no known marker set for a {} arm fits this recording (labels: {}{}); "
                          "name the plate and bracelet markers (--plate A,B,C --bracelet "
                          "W1,W2,W3,W4)",
                          sideName(side), labels, t.labels.size() > 40 ? ", …" : ""));
}

}  // namespace exofit::workspace
