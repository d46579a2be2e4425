// SPDX-License-Identifier: GPL-3.0-or-later
// The OpenSim TRC reader (PathFileType 4): tab- or comma-separated, markers looked up by label,
// empty cells or NaN for gaps. The header's NumFrames is advisory: real files disagree with
// their row count in both directions, so a mismatch is a warning, not an error.
#pragma once

#include <filesystem>
#include <string_view>

#include "exofit/io/mocap_io.h"

namespace exofit::io {

// Reads a TRC file. Errors: as readMocap.
Result<LoadedMocap> readTrc(const std::filesystem::path& path,
                            const MocapReadOptions& options = {});

// Parses the text of a TRC file; `source` names it in messages. Errors: UnsupportedFormat (no
// PathFileType line), MalformedFile (header or a row that does not parse, with its line),
// TruncatedFile (last row cut short), UnitsUndetermined, MissingData (no markers, no rows).
Result<LoadedMocap> parseTrc(std::string_view text, std::string_view source,
                             const MocapReadOptions& options = {});

}  // namespace exofit::io
