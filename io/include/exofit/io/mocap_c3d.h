// SPDX-License-Identifier: GPL-3.0-or-later
// The C3D reader (https://www.c3d.org): Intel, DEC and MIPS processor formats, integer storage
// (scaled by POINT:SCALE) and float storage, point labels over POINT:LABELS, LABELS2, …,
// residual words (a negative residual marks an invalid point), frame counts beyond 65535 from
// TRIAL:ACTUAL_*_FIELD. Analog samples are skipped.
#pragma once

#include <filesystem>
#include <string_view>

#include "exofit/io/mocap_io.h"

namespace exofit::io {

// Reads a C3D file. Errors: as readMocap.
Result<LoadedMocap> readC3d(const std::filesystem::path& path,
                            const MocapReadOptions& options = {});

// Parses the bytes of a C3D file; `source` names it in messages. Errors: UnsupportedFormat (no
// C3D key byte), MalformedFile (bad processor type, parameter records, data start, label
// dimensions), TruncatedFile (header, parameters or frames cut short), UnitsUndetermined
// (POINT:UNITS not a length unit), MissingData (no 3D points or no frames).
Result<LoadedMocap> parseC3d(std::string_view bytes, std::string_view source,
                             const MocapReadOptions& options = {});

}  // namespace exofit::io
