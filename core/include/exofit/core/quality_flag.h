// SPDX-License-Identifier: GPL-3.0-or-later
// A finding about the quality of a result that does not stop the pipeline but must travel with
// it (a landmark found with low confidence, an axis that breaks a geometric rule).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace exofit {

enum class FlagSeverity { Info, Warning };

std::string_view severityName(FlagSeverity severity);              // "info" / "warning"
std::optional<FlagSeverity> parseSeverity(std::string_view text);  // inverse of severityName

struct QualityFlag {
  std::string code;  // stable snake_case identifier, e.g. "a3_off_elbow"
  FlagSeverity severity = FlagSeverity::Warning;
  std::string message;  // one line: what was found, the figure, what it means
};

}  // namespace exofit
