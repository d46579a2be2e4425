// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/quality_flag.h"

namespace exofit {

std::string_view severityName(FlagSeverity severity) {
  return severity == FlagSeverity::Info ? "info" : "warning";
}

std::optional<FlagSeverity> parseSeverity(std::string_view text) {
  if (text == "info") return FlagSeverity::Info;
  if (text == "warning") return FlagSeverity::Warning;
  return std::nullopt;
}

}  // namespace exofit
