// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/part_report.h"

#include <algorithm>

namespace exofit {

std::string_view gateCriterionName(GateCriterion criterion) {
  switch (criterion) {
    case GateCriterion::Closed:
      return "closed";
    case GateCriterion::EdgeManifold:
      return "edge_manifold";
    case GateCriterion::ConsistentOrientation:
      return "consistent_orientation";
    case GateCriterion::NoSelfIntersections:
      return "no_self_intersections";
    case GateCriterion::SingleComponent:
      return "single_component";
    case GateCriterion::PositiveVolume:
      return "positive_volume";
    case GateCriterion::MinimumWall:
      return "minimum_wall";
    case GateCriterion::PrinterResolution:
      return "printer_resolution";
  }
  return "unknown";
}

std::string_view checkOutcomeName(CheckOutcome outcome) {
  switch (outcome) {
    case CheckOutcome::Passed:
      return "passed";
    case CheckOutcome::Failed:
      return "failed";
    case CheckOutcome::Skipped:
      return "skipped";
  }
  return "unknown";
}

bool GateReport::passed() const {
  return !checks.empty() && std::ranges::all_of(checks, [](const GateCheck& c) {
    return c.outcome == CheckOutcome::Passed;
  });
}

const GateCheck* GateReport::firstFailure() const {
  for (const GateCheck& c : checks)
    if (c.outcome == CheckOutcome::Failed) return &c;
  for (const GateCheck& c : checks)
    if (c.outcome != CheckOutcome::Passed) return &c;
  return nullptr;
}

const GateCheck* GateReport::check(GateCriterion criterion) const {
  for (const GateCheck& c : checks)
    if (c.criterion == criterion) return &c;
  return nullptr;
}

}  // namespace exofit
