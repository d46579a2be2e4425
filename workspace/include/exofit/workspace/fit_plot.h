// SPDX-License-Identifier: GPL-3.0-or-later
// The plot of P(k) over k for several devices against one user ([PM18] Fig. 13), as SVG text
// or a PNG image: one straight line per device, labelled with P(0) and P(1).
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "exofit/core/error.h"

namespace exofit::workspace {

// One device's line.
struct FitCurve {
  std::string label;  // legend text, e.g. "coronal clavicle"
  double p0 = 0.0;    // P(0) = |R ∩ M| / |R|
  double p1 = 0.0;    // P(1) = |R ∩ M| / |M|
};

struct FitPlotOptions {
  std::string title = "Anatomic fitting index P(k)";  // heading above the plot
  int widthPx = 1200;                                 // image size (PNG pixels, SVG units)
  int heightPx = 800;
};

// The plot as an SVG document. Assertion: at least one curve.
std::string fitPlotSvg(std::span<const FitCurve> curves, const FitPlotOptions& options = {});

// Writes the plot atomically as SVG or PNG, chosen by the extension. Errors:
// UnsupportedFormat (another extension), InvalidArgument (no curves or a P outside [0, 1]),
// OutputWriteFailed.
Status writeFitPlot(const std::filesystem::path& path, std::span<const FitCurve> curves,
                    const FitPlotOptions& options = {});

}  // namespace exofit::workspace
