// SPDX-License-Identifier: GPL-3.0-or-later
// OpenSim TRC (PathFileType 4): line 1 "PathFileType 4 (X/Y/Z) name", line 2 the header keys,
// line 3 their values, line 4 "Frame# Time label …" with one label every third column, line 5
// "X1 Y1 Z1 …", then one row per frame.
#include "exofit/io/mocap_trc.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

#include "file_access.h"
#include "mocap_text.h"

namespace exofit::io {

namespace {

using detail::parseNumber;
using detail::splitCells;
using detail::TextLine;

Error malformed(std::string_view source, size_t line, std::string_view what) {
  return Error{ErrorCode::MalformedFile, fmt::format("{}: line {}: {}", source, line, what)};
}

}  // namespace

Result<LoadedMocap> parseTrc(std::string_view text, std::string_view source,
                             const MocapReadOptions& options) {
  const std::vector<TextLine> lines = detail::splitLines(text);
  if (lines.empty() || !lines[0].text.starts_with("PathFileType"))
    return fail(
        ErrorCode::UnsupportedFormat,
        fmt::format("{}: not a TRC file (the first line must start with PathFileType)", source));
  const char delimiter = lines[0].text.find('\t') != std::string_view::npos ? '\t' : ',';
  if (lines.size() < 5)
    return fail(
        ErrorCode::TruncatedFile,
        fmt::format("{}: the TRC header needs 5 lines, the file has {}", source, lines.size()));

  // Lines 2–3: header keys and values.
  std::vector<std::string_view> keys = splitCells(lines[1].text, delimiter);
  std::vector<std::string_view> values = splitCells(lines[2].text, delimiter);
  std::map<std::string, std::string, std::less<>> header;
  for (size_t i = 0; i < keys.size() && i < values.size(); ++i)
    if (!keys[i].empty()) header[std::string(keys[i])] = std::string(values[i]);
  auto headerNumber = [&](std::string_view key) -> std::optional<double> {
    const auto it = header.find(key);
    return it == header.end() ? std::nullopt : parseNumber(it->second);
  };

  LoadedMocap out;
  MocapFileInfo& info = out.info;
  info.format = MocapFormat::Trc;
  info.encoding = delimiter == '\t' ? "text-tab" : "text-comma";
  LengthUnit unit = LengthUnit::Millimetre;
  if (options.units) {
    unit = *options.units;
  } else if (const auto it = header.find("Units"); it != header.end()) {
    const std::optional<LengthUnit> parsed = parseUnit(it->second);
    if (!parsed)
      return fail(ErrorCode::UnitsUndetermined,
                  fmt::format("{}: TRC Units is '{}', not a length unit (mm, cm, dm, m); give "
                              "the unit explicitly",
                              source, it->second));
    unit = *parsed;
  } else {
    info.warnings.push_back("the TRC header has no Units; millimetres assumed");
  }
  info.unit = unit;
  const double toMm = millimetresPer(unit);

  // Line 4: labels, one every third column from column 3.
  std::vector<std::string_view> labelCells = splitCells(lines[3].text, delimiter);
  if (labelCells.size() < 2 || labelCells[0] != "Frame#")
    return std::unexpected(malformed(source, 4, "expected 'Frame#' and 'Time' then marker labels"));
  MarkerTrajectories& t = out.trajectories;
  for (size_t i = 2; i < labelCells.size(); ++i) {
    if (labelCells[i].empty()) continue;
    if ((i - 2) % 3 != 0)
      return std::unexpected(
          malformed(source, 4,
                    fmt::format("marker label '{}' is in column {}, not on a multiple of three",
                                labelCells[i], i + 1)));
    t.labels.emplace_back(labelCells[i]);
  }
  if (t.labels.empty())
    return fail(ErrorCode::MissingData, fmt::format("{}: the TRC file names no markers", source));
  const size_t markers = t.labels.size();
  if (const auto declaredMarkers = headerNumber("NumMarkers");
      declaredMarkers && static_cast<size_t>(*declaredMarkers) != markers)
    info.warnings.push_back(
        fmt::format("the header declares {} markers, line 4 names {}", *declaredMarkers, markers));
  t.frameRateHz = headerNumber("DataRate").value_or(0.0);

  // Rows.
  const size_t width = 2 + 3 * markers;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values3;
  std::vector<long> frameNumbers;
  for (size_t li = 5; li < lines.size(); ++li) {
    const TextLine& line = lines[li];
    if (line.text.find_first_not_of(" \t,") == std::string_view::npos) continue;
    std::vector<std::string_view> cells = splitCells(line.text, delimiter);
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
      cells.resize(width);  // trailing markers without values are gaps
    }
    for (size_t c = width; c < cells.size(); ++c)
      if (!cells[c].empty())
        return std::unexpected(
            malformed(source, line.number,
                      fmt::format("{} columns, but line 4 names {} markers ({} columns)",
                                  cells.size(), markers, width)));
    const std::optional<double> frame = parseNumber(cells[0]);
    if (!frame || !std::isfinite(*frame))
      return std::unexpected(malformed(source, line.number,
                                       fmt::format("frame number '{}' is not a number", cells[0])));
    frameNumbers.push_back(static_cast<long>(*frame));
    for (size_t c = 2; c < width; ++c) {
      if (cells[c].empty()) {
        values3.push_back(nan);
        continue;
      }
      const std::optional<double> v = parseNumber(cells[c]);
      if (!v)
        return std::unexpected(malformed(
            source, line.number, fmt::format("column {} ('{}') is not a number", c + 1, cells[c])));
      values3.push_back(*v * toMm);
    }
  }
  const Eigen::Index frames = static_cast<Eigen::Index>(frameNumbers.size());
  if (frames == 0)
    return fail(ErrorCode::MissingData, fmt::format("{}: the TRC file has no data rows", source));
  t.positionsMm = Eigen::Map<const MarkerPositions>(values3.data(), frames,
                                                    static_cast<Eigen::Index>(3 * markers));
  t.firstFrame = frameNumbers.front();
  info.storedFrames = frames;
  info.declaredFrames = static_cast<Eigen::Index>(headerNumber("NumFrames").value_or(frames));
  if (info.declaredFrames != frames)
    info.warnings.push_back(fmt::format("the header declares {} frames, the file holds {}",
                                        info.declaredFrames, frames));
  for (Eigen::Index f = 0; f < frames; ++f)
    for (Eigen::Index m = 0; m < static_cast<Eigen::Index>(markers); ++m)
      if (!t.visible(f, m)) {
        ++info.missingSamples;
        t.positionsMm.row(f).segment<3>(3 * m).setConstant(nan);
      }
  return out;
}

Result<LoadedMocap> readTrc(const std::filesystem::path& path, const MocapReadOptions& options) {
  Result<std::string> text = detail::readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  return parseTrc(*text, path.string(), options);
}

}  // namespace exofit::io
