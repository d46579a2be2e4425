// SPDX-License-Identifier: GPL-3.0-or-later
// Text files compiled into the binary (generated at build time by pipeline/report/tools/embed.mjs
// from the bundled viewer and the report's style sheet).
#pragma once

#include <string_view>

namespace exofit::pipeline::assets {

extern const std::string_view kViewerJs;   // three.js + pipeline/report/src/viewer.js, minified
extern const std::string_view kReportCss;  // pipeline/report/src/report.css

}  // namespace exofit::pipeline::assets
