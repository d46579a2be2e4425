// SPDX-License-Identifier: GPL-3.0-or-later
// Vicon Nexus "Export CSV": sections (Devices, Joints, Model Outputs, Segments, Trajectories),
// each a title line, a rate line, a label line, a component line, a unit line and rows, ended
// by an empty line. Only Trajectories holds marker positions.
#include "exofit/io/mocap_vicon_csv.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>

#include "file_access.h"
#include "mocap_text.h"

namespace exofit::io {

namespace {

using detail::parseNumber;
using detail::splitCells;
using detail::TextLine;

constexpr std::array<std::string_view, 5> kSections{"Trajectories", "Devices", "Model Outputs",
                                                    "Segments", "Joints"};

bool isSectionTitle(std::string_view firstCell) {
  for (std::string_view s : kSections)
    if (firstCell == s) return true;
  return false;
}

Error malformed(std::string_view source, size_t line, std::string_view what) {
  return Error{ErrorCode::MalformedFile, fmt::format("{}: line {}: {}", source, line, what)};
}

}  // namespace

Result<LoadedMocap> parseViconCsv(std::string_view text, std::string_view source,
                                  const MocapReadOptions& options) {
  const std::vector<TextLine> lines = detail::splitLines(text);
  size_t first = 0;
  while (first < lines.size() &&
         lines[first].text.find_first_not_of(" ,") == std::string_view::npos)
    ++first;
  if (first == lines.size() || !isSectionTitle(splitCells(lines[first].text, ',')[0]))
    return fail(ErrorCode::UnsupportedFormat,
                fmt::format("{}: not a Vicon CSV export (the first line must be a section title "
                            "such as 'Trajectories')",
                            source));
  size_t title = first;
  while (title < lines.size() && splitCells(lines[title].text, ',')[0] != "Trajectories") ++title;
  if (title == lines.size())
    return fail(ErrorCode::MissingData,
                fmt::format("{}: the Vicon CSV export has no Trajectories section (export the "
                            "marker trajectories from Nexus)",
                            source));
  if (title + 4 >= lines.size())
    return fail(ErrorCode::TruncatedFile,
                fmt::format("{}: the Trajectories section ends inside its 5 header lines", source));

  LoadedMocap out;
  MocapFileInfo& info = out.info;
  info.format = MocapFormat::ViconCsv;
  info.encoding = "text-comma";
  MarkerTrajectories& t = out.trajectories;

  const TextLine& rateLine = lines[title + 1];
  const std::optional<double> rate = parseNumber(splitCells(rateLine.text, ',')[0]);
  if (!rate || !std::isfinite(*rate) || *rate < 0.0)
    return std::unexpected(malformed(source, rateLine.number, "expected the frame rate"));
  t.frameRateHz = *rate;

  const TextLine& labelLine = lines[title + 2];
  std::vector<std::string_view> labels = splitCells(labelLine.text, ',');
  for (size_t i = 2; i < labels.size(); ++i) {
    if (labels[i].empty()) continue;
    if ((i - 2) % 3 != 0)
      return std::unexpected(
          malformed(source, labelLine.number,
                    fmt::format("marker label '{}' is in column {}, not on a multiple of three",
                                labels[i], i + 1)));
    t.labels.emplace_back(labels[i]);
  }
  if (t.labels.empty())
    return fail(ErrorCode::MissingData,
                fmt::format("{}: the Trajectories section names no markers", source));
  const size_t markers = t.labels.size();
  const size_t width = 2 + 3 * markers;

  const TextLine& componentLine = lines[title + 3];
  if (splitCells(componentLine.text, ',')[0] != "Frame")
    return std::unexpected(
        malformed(source, componentLine.number, "expected 'Frame,Sub Frame,X,Y,Z,…'"));

  // Units per column; every coordinate column must name a length unit.
  const TextLine& unitLine = lines[title + 4];
  std::vector<std::string_view> unitCells = splitCells(unitLine.text, ',');
  std::vector<double> toMm(3 * markers, 1.0);
  std::optional<LengthUnit> common;
  for (size_t c = 0; c < 3 * markers; ++c) {
    LengthUnit unit = LengthUnit::Millimetre;
    if (options.units) {
      unit = *options.units;
    } else {
      const std::string_view cell = 2 + c < unitCells.size() ? unitCells[2 + c] : "";
      const std::optional<LengthUnit> parsed = parseUnit(cell);
      if (!parsed)
        return fail(ErrorCode::UnitsUndetermined,
                    fmt::format("{}: line {}: column {} has unit '{}', not a length unit (mm, "
                                "cm, dm, m); give the unit explicitly",
                                source, unitLine.number, c + 3, cell));
      unit = *parsed;
    }
    if (!common) common = unit;
    toMm[c] = millimetresPer(unit);
  }
  info.unit = common.value_or(LengthUnit::Millimetre);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values;
  std::vector<long> frameNumbers;
  for (size_t li = title + 5; li < lines.size(); ++li) {
    const TextLine& line = lines[li];
    if (line.text.find_first_not_of(" ,") == std::string_view::npos) break;  // end of section
    std::vector<std::string_view> cells = splitCells(line.text, ',');
    if (cells.size() < width) {
      if (!line.terminated) {
        const std::string what =
            fmt::format("{}: the last row (line {}) is cut short: {} of {} columns", source,
                        line.number, cells.size(), width);
        if (options.truncated == TruncatedData::Fail)
          return fail(ErrorCode::TruncatedFile, what + "; allow truncated files to drop it");
        info.warnings.push_back(what + "; dropped");
        break;
      }
      cells.resize(width);
    }
    for (size_t c = width; c < cells.size(); ++c)
      if (!cells[c].empty())
        return std::unexpected(
            malformed(source, line.number,
                      fmt::format("{} columns, but the label line names {} markers ({} columns)",
                                  cells.size(), markers, width)));
    const std::optional<double> frame = parseNumber(cells[0]);
    if (!frame || !std::isfinite(*frame))
      return std::unexpected(malformed(source, line.number,
                                       fmt::format("frame number '{}' is not a number", cells[0])));
    frameNumbers.push_back(static_cast<long>(*frame));
    for (size_t c = 2; c < width; ++c) {
      if (cells[c].empty()) {
        values.push_back(nan);
        continue;
      }
      const std::optional<double> v = parseNumber(cells[c]);
      if (!v)
        return std::unexpected(malformed(
            source, line.number, fmt::format("column {} ('{}') is not a number", c + 1, cells[c])));
      values.push_back(*v * toMm[c - 2]);
    }
  }
  const Eigen::Index frames = static_cast<Eigen::Index>(frameNumbers.size());
  if (frames == 0)
    return fail(ErrorCode::MissingData,
                fmt::format("{}: the Trajectories section has no rows", source));
  t.positionsMm = Eigen::Map<const MarkerPositions>(values.data(), frames,
                                                    static_cast<Eigen::Index>(3 * markers));
  t.firstFrame = frameNumbers.front();
  info.storedFrames = info.declaredFrames = frames;
  for (Eigen::Index f = 0; f < frames; ++f)
    for (Eigen::Index m = 0; m < static_cast<Eigen::Index>(markers); ++m)
      if (!t.visible(f, m)) {
        ++info.missingSamples;
        t.positionsMm.row(f).segment<3>(3 * m).setConstant(nan);
      }
  return out;
}

Result<LoadedMocap> readViconCsv(const std::filesystem::path& path,
                                 const MocapReadOptions& options) {
  Result<std::string> text = detail::readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  return parseViconCsv(*text, path.string(), options);
}

}  // namespace exofit::io
