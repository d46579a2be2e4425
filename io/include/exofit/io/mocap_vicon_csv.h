// SPDX-License-Identifier: GPL-3.0-or-later
// The Vicon Nexus CSV export reader: the "Trajectories" section (rate line, labels every third
// column, Frame/Sub Frame/X/Y/Z line, units line, one row per frame, empty cells for gaps);
// other sections (Devices, Model Outputs) are skipped. UTF-8 BOM and CRLF are accepted.
#pragma once

#include <filesystem>
#include <string_view>

#include "exofit/io/mocap_io.h"

namespace exofit::io {

// Reads a Vicon CSV export. Errors: as readMocap.
Result<LoadedMocap> readViconCsv(const std::filesystem::path& path,
                                 const MocapReadOptions& options = {});

// Parses the text of a Vicon CSV export; `source` names it in messages. Errors:
// UnsupportedFormat (no section header), MissingData (no Trajectories section, no markers, no
// rows), MalformedFile (a line that does not parse, with its number), TruncatedFile (last row
// cut short), UnitsUndetermined.
Result<LoadedMocap> parseViconCsv(std::string_view text, std::string_view source,
                                  const MocapReadOptions& options = {});

}  // namespace exofit::io
