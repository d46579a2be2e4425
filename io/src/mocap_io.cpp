// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/mocap_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "exofit/io/mocap_c3d.h"
#include "exofit/io/mocap_trc.h"
#include "exofit/io/mocap_vicon_csv.h"
#include "file_access.h"

namespace exofit::io {

std::string_view mocapFormatName(MocapFormat format) {
  switch (format) {
    case MocapFormat::C3d:
      return "c3d";
    case MocapFormat::Trc:
      return "trc";
    case MocapFormat::ViconCsv:
      return "vicon-csv";
  }
  return "unknown";
}

std::optional<MocapFormat> mocapFormatFromPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".c3d") return MocapFormat::C3d;
  if (ext == ".trc") return MocapFormat::Trc;
  if (ext == ".csv") return MocapFormat::ViconCsv;
  return std::nullopt;
}

Result<LoadedMocap> readMocap(const std::filesystem::path& path, const MocapReadOptions& options) {
  Result<std::string> bytes = detail::readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  std::optional<MocapFormat> format = mocapFormatFromPath(path);
  if (!format) {
    // No known extension: recognise the content (C3D key byte, TRC first word, CSV title).
    std::string_view text = *bytes;
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    if (bytes->size() >= 512 && static_cast<unsigned char>((*bytes)[1]) == 0x50)
      format = MocapFormat::C3d;
    else if (text.starts_with("PathFileType"))
      format = MocapFormat::Trc;
    else if (text.starts_with("Trajectories") || text.starts_with("Devices"))
      format = MocapFormat::ViconCsv;
  }
  if (!format)
    return fail(ErrorCode::UnsupportedFormat,
                fmt::format("{}: not a motion-capture file exofit reads (C3D, OpenSim TRC or "
                            "Vicon CSV export)",
                            path.string()));
  switch (*format) {
    case MocapFormat::C3d:
      return parseC3d(*bytes, path.string(), options);
    case MocapFormat::Trc:
      return parseTrc(*bytes, path.string(), options);
    case MocapFormat::ViconCsv:
      return parseViconCsv(*bytes, path.string(), options);
  }
  return fail(ErrorCode::UnsupportedFormat, path.string());
}

}  // namespace exofit::io
