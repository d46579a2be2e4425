// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/marker_trajectories.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace exofit {

namespace {

std::string_view withoutPrefix(std::string_view label) {
  const size_t colon = label.rfind(':');
  return colon == std::string_view::npos ? label : label.substr(colon + 1);
}

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string labelList(const std::vector<std::string>& labels) {
  std::string out;
  const size_t shown = std::min<size_t>(labels.size(), 60);
  for (size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + labels[i];
  if (labels.size() > shown) out += fmt::format(", … ({} in all)", labels.size());
  return out;
}

}  // namespace

Result<Eigen::Index> findMarker(const MarkerTrajectories& t, std::string_view name) {
  for (size_t i = 0; i < t.labels.size(); ++i)
    if (t.labels[i] == name) return static_cast<Eigen::Index>(i);
  std::vector<size_t> matches;
  for (size_t i = 0; i < t.labels.size(); ++i)
    if (equalsIgnoringCase(withoutPrefix(t.labels[i]), withoutPrefix(name))) matches.push_back(i);
  if (matches.size() == 1) return static_cast<Eigen::Index>(matches.front());
  if (matches.empty())
    return fail(ErrorCode::MissingData,
                fmt::format("no marker named '{}'; the file has: {}", name, labelList(t.labels)));
  std::string which;
  for (size_t i : matches) which += (which.empty() ? "" : ", ") + t.labels[i];
  return fail(ErrorCode::InvalidArgument,
              fmt::format("marker name '{}' is ambiguous ({}); give the full label", name, which));
}

Eigen::Index visibleFrames(const MarkerTrajectories& t, Eigen::Index marker) {
  Eigen::Index n = 0;
  for (Eigen::Index f = 0; f < t.frameCount(); ++f) n += t.visible(f, marker) ? 1 : 0;
  return n;
}

}  // namespace exofit
