// SPDX-License-Identifier: GPL-3.0-or-later
// Point clouds: PLY and PCD through PCL (its readers after exofit's structural checks, its
// writers into an atomic temporary), XYZ/CSV through point_cloud_text.cpp. This is the only
// translation unit of io that includes PCL.
#include "exofit/io/point_cloud_io.h"

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>

#include "exofit/core/atomic_file.h"
#include "exofit/core/progress.h"
#include "file_access.h"
#include "format_checks.h"
#include "point_cloud_text.h"
#include "text_scan.h"

namespace exofit::io {

namespace fs = std::filesystem;

namespace {

enum class CloudFormat { Ply, Pcd, Xyz, Csv };

std::optional<CloudFormat> cloudFormatFromPath(const fs::path& path) {
  std::string ext = path.extension().string();
  std::ranges::transform(ext, ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".xyz") return CloudFormat::Xyz;
  if (ext == ".csv") return CloudFormat::Csv;
  return std::nullopt;
}

std::string_view cloudFormatName(CloudFormat f) {
  switch (f) {
    case CloudFormat::Ply:
      return "ply";
    case CloudFormat::Pcd:
      return "pcd";
    case CloudFormat::Xyz:
      return "xyz";
    case CloudFormat::Csv:
      return "csv";
  }
  return "ply";
}

std::unexpected<Error> failAt(ErrorCode code, const fs::path& path, std::string_view what) {
  return fail(code, fmt::format("{}: {}", path.string(), what));
}

// PCL prints its own errors on stderr; exofit reports one line of its own instead.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

// ---- PCD header check --------------------------------------------------------------------------

// PCL's reader trusts POINTS; a binary body shorter than POINTS × point size must be refused
// before it reads.
Status checkPcd(const fs::path& path, uint64_t fileSize) {
  auto prefix = detail::readPrefix(path, 1 << 16);
  if (!prefix) return std::unexpected(prefix.error());
  const std::string_view text = *prefix;
  std::vector<std::string_view> fields, sizes, counts;
  int64_t points = -1;
  std::string_view data;
  size_t pos = 0, dataEnd = 0;
  int lineNo = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) {
      if (prefix->size() >= fileSize)
        return failAt(ErrorCode::TruncatedFile, path, "PCD file ends inside its header");
      return failAt(ErrorCode::MalformedFile, path,
                    "PCD header has no DATA line in its first 64 KiB");
    }
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    detail::TextScanner s(line, /*hashComments=*/true);
    const std::string_view key = s.next();
    if (key.empty()) continue;
    std::vector<std::string_view> values;
    for (std::string_view t = s.next(); !t.empty(); t = s.next()) values.push_back(t);
    if (key == "FIELDS")
      fields = values;
    else if (key == "SIZE")
      sizes = values;
    else if (key == "COUNT")
      counts = values;
    else if (key == "POINTS") {
      if (values.size() != 1 || !detail::parseInteger(values[0], points) || points < 0)
        return failAt(ErrorCode::MalformedFile, path,
                      fmt::format("PCD header line {}: POINTS needs a count", lineNo));
    } else if (key == "DATA") {
      if (values.size() != 1)
        return failAt(ErrorCode::MalformedFile, path,
                      fmt::format("PCD header line {}: DATA needs ascii, binary or "
                                  "binary_compressed",
                                  lineNo));
      data = values[0];
      dataEnd = pos;
      break;
    } else if (key != "VERSION" && key != "TYPE" && key != "WIDTH" && key != "HEIGHT" &&
               key != "VIEWPOINT") {
      return failAt(
          ErrorCode::MalformedFile, path,
          fmt::format("PCD header line {}: unknown keyword '{}'", lineNo, detail::clipToken(key)));
    }
  }
  if (data.empty())
    return failAt(ErrorCode::MalformedFile, path, "is not a PCD file (no DATA line)");
  if (points < 0) return failAt(ErrorCode::MalformedFile, path, "PCD header has no POINTS line");
  if (sizes.size() != fields.size() || (!counts.empty() && counts.size() != fields.size()))
    return failAt(ErrorCode::MalformedFile, path,
                  "PCD header's FIELDS, SIZE and COUNT lists differ in length");
  for (const char* axis : {"x", "y", "z"})
    if (std::ranges::find(fields, std::string_view(axis)) == fields.end())
      return failAt(ErrorCode::MalformedFile, path,
                    fmt::format("PCD header has no '{}' field", axis));
  if (points == 0) return failAt(ErrorCode::MissingData, path, "PCD holds no points");
  uint64_t pointBytes = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    int64_t size = 0, count = 1;
    if (!detail::parseInteger(sizes[i], size) || size <= 0 ||
        (!counts.empty() && (!detail::parseInteger(counts[i], count) || count <= 0)))
      return failAt(ErrorCode::MalformedFile, path, "PCD header has an invalid SIZE or COUNT");
    pointBytes += static_cast<uint64_t>(size * count);
  }
  const uint64_t body = fileSize - dataEnd;
  if (data == "binary" && pointBytes * static_cast<uint64_t>(points) > body)
    return failAt(ErrorCode::TruncatedFile, path,
                  fmt::format("binary PCD declares {} points of {} bytes but holds {} bytes of "
                              "data",
                              points, pointBytes, body));
  if (data == "binary_compressed") {
    if (body < 8)
      return failAt(ErrorCode::TruncatedFile, path, "compressed PCD ends before its size fields");
    auto head = detail::readPrefix(path, dataEnd + 8);
    if (!head) return std::unexpected(head.error());
    uint32_t compressed = 0;
    std::memcpy(&compressed, head->data() + dataEnd, 4);
    if (compressed > body - 8)
      return failAt(
          ErrorCode::TruncatedFile, path,
          fmt::format("compressed PCD declares {} bytes but holds {}", compressed, body - 8));
  } else if (data == "ascii") {
    auto whole = detail::readWholeFile(path);
    if (!whole) return std::unexpected(whole.error());
    const std::string_view rest = std::string_view(*whole).substr(dataEnd);
    int64_t lines = 0;
    size_t p = 0;
    while (p < rest.size()) {
      size_t e = rest.find('\n', p);
      if (e == std::string_view::npos) e = rest.size();
      if (rest.substr(p, e - p).find_first_not_of(" \t\r") != std::string_view::npos) ++lines;
      p = e + 1;
    }
    if (lines < points)
      return failAt(ErrorCode::TruncatedFile, path,
                    fmt::format("ASCII PCD declares {} points but holds {} lines", points, lines));
  } else if (data != "binary") {
    return failAt(ErrorCode::MalformedFile, path,
                  fmt::format("PCD DATA '{}' is not ascii, binary or binary_compressed",
                              detail::clipToken(data)));
  }
  return {};
}

// ---- PCL blob → PointCloud ---------------------------------------------------------------------

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob,
                                    std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (const pcl::PCLPointField& f : blob.fields)
      if (f.name == name) return &f;
  return nullptr;
}

double fieldValue(const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& f, size_t offset) {
  const uint8_t* p = blob.data.data() + offset + f.offset;
  auto get = [&](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.datatype) {
    case pcl::PCLPointField::INT8:
      return get(int8_t{});
    case pcl::PCLPointField::UINT8:
      return get(uint8_t{});
    case pcl::PCLPointField::INT16:
      return get(int16_t{});
    case pcl::PCLPointField::UINT16:
      return get(uint16_t{});
    case pcl::PCLPointField::INT32:
      return get(int32_t{});
    case pcl::PCLPointField::UINT32:
      return get(uint32_t{});
    case pcl::PCLPointField::FLOAT64:
      return get(double{});
    default:
      return get(float{});
  }
}

Result<LoadedCloud> cloudFromBlob(const fs::path& path, const pcl::PCLPointCloud2& blob) {
  const pcl::PCLPointField* xyz[3] = {findField(blob, {"x"}), findField(blob, {"y"}),
                                      findField(blob, {"z"})};
  const pcl::PCLPointField* nrm[3] = {findField(blob, {"normal_x", "nx"}),
                                      findField(blob, {"normal_y", "ny"}),
                                      findField(blob, {"normal_z", "nz"})};
  if (!xyz[0] || !xyz[1] || !xyz[2])
    return failAt(ErrorCode::MalformedFile, path, "has no x, y and z fields");
  const bool hasNormals = nrm[0] && nrm[1] && nrm[2];
  const size_t n = static_cast<size_t>(blob.width) * blob.height;
  if (blob.data.size() < (n == 0 ? 0
                                 : (blob.height - 1) * static_cast<size_t>(blob.row_step) +
                                       static_cast<size_t>(blob.width) * blob.point_step))
    return failAt(ErrorCode::TruncatedFile, path, "holds less data than its point count");
  LoadedCloud out;
  std::vector<double> points, normals;
  points.reserve(3 * n);
  if (hasNormals) normals.reserve(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const size_t offset = (i / blob.width) * blob.row_step + (i % blob.width) * blob.point_step;
    double p[3], q[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) p[k] = fieldValue(blob, *xyz[k], offset);
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) {
      ++out.droppedInvalidPoints;
      continue;
    }
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return failAt(ErrorCode::NonFiniteValue, path,
                    fmt::format("point {} has an infinite coordinate", i));
    points.insert(points.end(), p, p + 3);
    if (hasNormals) {
      for (int k = 0; k < 3; ++k) q[k] = fieldValue(blob, *nrm[k], offset);
      normals.insert(normals.end(), q, q + 3);
    }
  }
  const auto m = static_cast<Eigen::Index>(points.size() / 3);
  if (m == 0)
    return failAt(ErrorCode::MissingData, path,
                  out.droppedInvalidPoints > 0
                      ? fmt::format("holds no valid points ({} are NaN)", out.droppedInvalidPoints)
                      : std::string("holds no points"));
  out.cloud.points = Eigen::Map<const Vertices>(points.data(), m, 3);
  if (hasNormals) {
    Vertices nv = Eigen::Map<const Vertices>(normals.data(), m, 3);
    const bool usable = nv.allFinite() && (nv.rowwise().norm().array() > 1e-12).all();
    if (usable)
      out.cloud.normals = nv.rowwise().normalized();
    else
      out.normalsDiscarded = true;
  }
  return out;
}

Result<LoadedCloud> readWithPcl(const fs::path& path, CloudFormat format, uint64_t size) {
  if (format == CloudFormat::Ply) {
    if (auto header = detail::checkPly(path); !header) return std::unexpected(header.error());
  } else if (auto st = checkPcd(path, size); !st) {
    return std::unexpected(st.error());
  }
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int status = -1;
  {
    QuietPcl quiet;
    try {
      if (format == CloudFormat::Ply) {
        pcl::PLYReader reader;
        status = reader.read(path.string(), blob, origin, orientation, version, 0);
      } else {
        pcl::PCDReader reader;
        status = reader.read(path.string(), blob, origin, orientation, version, 0);
      }
    } catch (const std::exception& e) {
      return failAt(
          ErrorCode::MalformedFile, path,
          fmt::format("PCL cannot read it as {} ({})", cloudFormatName(format), e.what()));
    }
  }
  if (status < 0)
    return failAt(ErrorCode::MalformedFile, path,
                  fmt::format("PCL cannot read it as {}", cloudFormatName(format)));
  return cloudFromBlob(path, blob);
}

template <class PointT>
Status writeWithPcl(const fs::path& path, const PointCloud& cloud, CloudFormat format) {
  pcl::PointCloud<PointT> pc;
  pc.resize(static_cast<size_t>(cloud.size()));
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    PointT& p = pc[static_cast<size_t>(i)];
    p.x = static_cast<float>(cloud.points(i, 0));
    p.y = static_cast<float>(cloud.points(i, 1));
    p.z = static_cast<float>(cloud.points(i, 2));
    if constexpr (std::is_same_v<PointT, pcl::PointNormal>) {
      p.normal_x = static_cast<float>(cloud.normals(i, 0));
      p.normal_y = static_cast<float>(cloud.normals(i, 1));
      p.normal_z = static_cast<float>(cloud.normals(i, 2));
      p.curvature = 0.0f;
    }
  }
  AtomicOutputPath out(path);
  int status = -1;
  std::string reason;
  {
    QuietPcl quiet;
    try {
      if (format == CloudFormat::Ply) {
        pcl::PLYWriter writer;
        status = writer.write<PointT>(out.temporary().string(), pc, /*binary=*/true,
                                      /*use_camera=*/false);
      } else {
        pcl::PCDWriter writer;
        status = writer.writeBinary<PointT>(out.temporary().string(), pc);
      }
    } catch (const std::exception& e) {  // PCL throws pcl::IOException when it cannot open
      reason = e.what();
      status = -1;
    }
  }
  if (status != 0)
    return failAt(ErrorCode::OutputWriteFailed, path,
                  fmt::format("PCL could not write {}{}", cloudFormatName(format),
                              reason.empty() ? std::string() : " (" + reason + ")"));
  return out.commit();
}

}  // namespace

Result<LoadedCloud> readPointCloud(const fs::path& path, const CloudReadOptions& options) {
  const Result<std::uintmax_t> size = detail::checkInputFile(path);
  if (!size) return std::unexpected(size.error());
  const std::optional<CloudFormat> format = cloudFormatFromPath(path);
  if (!format)
    return failAt(ErrorCode::UnsupportedFormat, path,
                  fmt::format("unknown point-cloud extension '{}'; exofit reads .ply, .pcd, .xyz "
                              "and .csv",
                              path.extension().string()));
  if (*size <= 4096) {
    auto prefix = detail::readPrefix(path, 4096);
    if (!prefix) return std::unexpected(prefix.error());
    if (prefix->find_first_not_of(" \t\r\n\f\v") == std::string::npos)
      return failAt(ErrorCode::EmptyFile, path, "holds only whitespace");
  }
  Result<LoadedCloud> loaded = [&]() -> Result<LoadedCloud> {
    if (*format == CloudFormat::Ply || *format == CloudFormat::Pcd)
      return readWithPcl(path, *format, *size);
    auto cloud = detail::readCloudText(path);
    if (!cloud) return std::unexpected(cloud.error());
    LoadedCloud out;
    out.cloud = std::move(*cloud);
    if (out.cloud.hasNormals()) {
      const bool usable = (out.cloud.normals.rowwise().norm().array() > 1e-12).all();
      if (usable)
        out.cloud.normals.rowwise().normalize();
      else {
        out.cloud.normals.resize(0, 3);
        out.normalsDiscarded = true;
      }
    }
    return out;
  }();
  if (!loaded) return loaded;
  loaded->format = std::string(cloudFormatName(*format));
  if (loaded->droppedInvalidPoints > 0)
    logWarning(fmt::format("{}: {} points with NaN coordinates (no measurement) were removed",
                           path.string(), loaded->droppedInvalidPoints));
  if (loaded->normalsDiscarded)
    logWarning(fmt::format("{}: normals dropped: some are zero or not finite", path.string()));
  if (options.units) {
    loaded->unit = *options.units;
  } else {
    const Result<UnitInference> inferred = inferUnits(loaded->cloud.points);
    if (!inferred) return std::unexpected(withContext(inferred.error(), path.string()));
    loaded->unit = inferred->unit;
  }
  scaleToMillimetres(loaded->cloud.points, loaded->unit);
  return loaded;
}

Status writePointCloud(const fs::path& path, const PointCloud& cloud) {
  const std::optional<CloudFormat> format = cloudFormatFromPath(path);
  if (!format)
    return failAt(ErrorCode::UnsupportedFormat, path,
                  fmt::format("exofit writes point clouds as .ply, .pcd, .xyz or .csv, not '{}'",
                              path.extension().string()));
  if (cloud.size() == 0)
    return failAt(ErrorCode::InvalidArgument, path, "refusing to write an empty cloud");
  if (cloud.normals.rows() != 0 && cloud.normals.rows() != cloud.points.rows())
    return failAt(ErrorCode::InvalidArgument, path,
                  fmt::format("cloud has {} normals for {} points", cloud.normals.rows(),
                              cloud.points.rows()));
  if (!cloud.points.allFinite() || (cloud.hasNormals() && !cloud.normals.allFinite()))
    return failAt(ErrorCode::InvalidArgument, path, "cloud has NaN or infinite values");
  switch (*format) {
    case CloudFormat::Ply:
    case CloudFormat::Pcd:
      return cloud.hasNormals() ? writeWithPcl<pcl::PointNormal>(path, cloud, *format)
                                : writeWithPcl<pcl::PointXYZ>(path, cloud, *format);
    case CloudFormat::Xyz:
      return writeFileAtomically(path, detail::cloudText(cloud, detail::CloudTextStyle::Xyz));
    case CloudFormat::Csv:
      return writeFileAtomically(path, detail::cloudText(cloud, detail::CloudTextStyle::Csv));
  }
  return failAt(ErrorCode::UnsupportedFormat, path, "unsupported point-cloud format");
}

}  // namespace exofit::io
