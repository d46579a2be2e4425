// SPDX-License-Identifier: GPL-3.0-or-later
#include "point_cloud_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>
#include <vector>

#include "file_access.h"
#include "format_checks.h"
#include "text_scan.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  auto separator = [](char c) {
    return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r';
  };
  while (i < line.size()) {
    while (i < line.size() && separator(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !separator(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::ranges::transform(out, out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

// Column of each of x y z nx ny nz (−1: absent), from a header's names.
std::optional<std::array<int, 6>> columnsFromHeader(const std::vector<std::string_view>& names) {
  std::array<int, 6> col{-1, -1, -1, -1, -1, -1};
  const std::array<std::array<const char*, 2>, 6> aliases{{{"x", "x"},
                                                           {"y", "y"},
                                                           {"z", "z"},
                                                           {"nx", "normal_x"},
                                                           {"ny", "normal_y"},
                                                           {"nz", "normal_z"}}};
  for (size_t c = 0; c < names.size(); ++c) {
    const std::string name = lower(names[c]);
    for (size_t k = 0; k < 6; ++k)
      if (col[k] < 0 && (name == aliases[k][0] || name == aliases[k][1]))
        col[k] = static_cast<int>(c);
  }
  if (col[0] < 0 || col[1] < 0 || col[2] < 0) return std::nullopt;
  if (col[3] < 0 || col[4] < 0 || col[5] < 0) col[3] = col[4] = col[5] = -1;
  return col;
}

bool isComment(std::string_view line) {
  const size_t first = line.find_first_not_of(" \t");
  return first == std::string_view::npos || line[first] == '#' || line.substr(first, 2) == "//";
}

}  // namespace

Result<PointCloud> readCloudText(const fs::path& path) {
  auto bytes = readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  const std::string_view text = *bytes;
  if (looksBinary(text.substr(0, 4096)))
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: holds binary data; XYZ and CSV are text formats", path.string()));
  std::optional<std::array<int, 6>> columns;  // from a header line
  size_t width = 0;                           // fields per data line
  int firstDataLine = 0;
  std::vector<double> values;  // all fields of all data lines when headerless, else x y z nx ny nz
  auto bad = [&](ErrorCode code, int lineNo, std::string_view what) {
    return fail(code, fmt::format("{}: line {}: {}", path.string(), lineNo, what));
  };
  size_t pos = 0;
  int lineNo = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    if (isComment(line)) continue;
    const std::vector<std::string_view> fields = splitFields(line);
    if (fields.empty()) continue;
    double probe;
    if (firstDataLine == 0 && !columns && !parseNumber(fields[0], probe)) {
      columns = columnsFromHeader(fields);
      if (!columns)
        return bad(ErrorCode::MalformedFile, lineNo,
                   "header line names no x, y and z columns (or '" +
                       std::string(clipToken(fields[0])) + "' is not a number)");
      width = fields.size();
      continue;
    }
    if (firstDataLine == 0) {
      firstDataLine = lineNo;
      if (!columns) width = fields.size();
      if (width < 3)
        return bad(ErrorCode::MalformedFile, lineNo,
                   fmt::format("{} values; a point needs x, y and z", fields.size()));
    }
    if (fields.size() != width)
      return bad(
          ErrorCode::MalformedFile, lineNo,
          fmt::format("{} values, but {} has {}", fields.size(),
                      columns ? "the header" : fmt::format("line {}", firstDataLine), width));
    auto number = [&](size_t c) -> Result<double> {
      double v;
      if (!parseNumber(fields[c], v))
        return bad(ErrorCode::MalformedFile, lineNo,
                   fmt::format("'{}' is not a number", clipToken(fields[c])));
      if (!std::isfinite(v))
        return bad(ErrorCode::NonFiniteValue, lineNo,
                   fmt::format("'{}' is not a finite number", clipToken(fields[c])));
      return v;
    };
    if (columns) {
      for (int c : *columns) {
        if (c < 0) break;
        auto v = number(static_cast<size_t>(c));
        if (!v) return std::unexpected(v.error());
        values.push_back(*v);
      }
    } else {
      for (size_t c = 0; c < width; ++c) {
        auto v = number(c);
        if (!v) return std::unexpected(v.error());
        values.push_back(*v);
      }
    }
  }
  const size_t stride = columns ? ((*columns)[3] >= 0 ? 6 : 3) : width;
  const size_t n = stride == 0 ? 0 : values.size() / stride;
  if (n == 0)
    return fail(ErrorCode::MissingData, fmt::format("{}: holds no points", path.string()));
  // Headerless: columns 4–6 are normals only if every row's triple has unit length (colours,
  // intensities and labels do not).
  bool normals = columns ? (*columns)[3] >= 0 : false;
  if (!columns && width >= 6) {
    normals = true;
    for (size_t i = 0; i < n && normals; ++i) {
      const double* r = &values[i * stride + 3];
      normals = std::abs(std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) - 1.0) < 1e-3;
    }
  }
  PointCloud cloud;
  cloud.points.resize(static_cast<Eigen::Index>(n), 3);
  if (normals) cloud.normals.resize(static_cast<Eigen::Index>(n), 3);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      cloud.points(static_cast<Eigen::Index>(i), k) = values[i * stride + static_cast<size_t>(k)];
      if (normals)
        cloud.normals(static_cast<Eigen::Index>(i), k) =
            values[i * stride + 3 + static_cast<size_t>(k)];
    }
  return cloud;
}

std::string cloudText(const PointCloud& cloud, CloudTextStyle style) {
  const bool normals = cloud.hasNormals();
  const char* sep = style == CloudTextStyle::Csv ? "," : " ";
  std::string out;
  out.reserve(static_cast<size_t>(cloud.size()) * (normals ? 80 : 40) + 32);
  if (style == CloudTextStyle::Csv) out += normals ? "x,y,z,nx,ny,nz\n" : "x,y,z\n";
  auto it = std::back_inserter(out);
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    fmt::format_to(it, "{}{}{}{}{}", cloud.points(i, 0), sep, cloud.points(i, 1), sep,
                   cloud.points(i, 2));
    if (normals)
      fmt::format_to(it, "{}{}{}{}{}{}", sep, cloud.normals(i, 0), sep, cloud.normals(i, 1), sep,
                     cloud.normals(i, 2));
    out.push_back('\n');
  }
  return out;
}

}  // namespace exofit::io::detail
