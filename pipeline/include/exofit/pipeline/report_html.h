// SPDX-License-Identifier: GPL-3.0-or-later
// report.html: one self-contained page (no network, no file beside it) with an interactive 3D
// view (three.js, bundled at build time), pictures, tables and links. The design pipeline fills a
// ReportDocument; this file only knows how to draw one.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/transform.h"

namespace exofit::pipeline {

// How a mesh is drawn in the 3D view.
enum class ReportGeometry {
  Surface,  // shaded triangles
  Points,   // a point cloud (faces ignored)
};

// One object of the 3D view, in the body frame (mm).
struct ReportMesh {
  std::string name = {};          // shown in tooltips and the console handle
  std::string layer = {};         // toggle group ("scan", "parts", "workspace: human")
  std::string color = "#c8c8c8";  // CSS colour
  double opacity = 1.0;           // 0–1
  ReportGeometry geometry = ReportGeometry::Surface;
  bool pickable = false;     // landmark correction clicks land on it
  Mesh mesh = {};            // body frame, mm
  double pointSizeMm = 4.0;  // for Points
};

// A labelled point of the 3D view (body frame, mm).
struct ReportMarker {
  std::string name = {};  // the label, also the override key (P1 … P11, P4prime)
  Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
  std::string color = "#d62728";
  bool overridable = true;  // offered in the landmark-correction list
};

// A labelled line of the 3D view (body frame, mm).
struct ReportAxis {
  std::string name = {};
  Eigen::Vector3d pointMm = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit
  double halfLengthMm = 120.0;
  std::string color = "#1f77b4";
};

// A table; cells are plain text (escaped when written).
struct ReportTable {
  std::string caption = {};
  std::vector<std::string> header = {};
  std::vector<std::vector<std::string>> rows = {};
  std::vector<int> rowStatus = {};  // per row: 0 plain, 1 good, 2 warning, 3 bad (may be empty)
};

// A picture: PNG or SVG bytes, embedded as a data URI.
struct ReportImage {
  std::string caption = {};
  std::string mimeType = "image/png";  // "image/png" or "image/svg+xml"
  std::string bytes = {};
  std::string linkHref = {};  // the file in the output folder (relative), or empty
};

// A link to an output file (relative to the report).
struct ReportLink {
  std::string label = {};
  std::string href = {};
  std::string note = {};  // size, what it is
};

// One section of the page.
struct ReportSection {
  std::string id = {};                       // HTML anchor
  std::string heading = {};                  // shown as <h2>
  std::vector<std::string> paragraphs = {};  // plain text
  std::vector<ReportTable> tables = {};
  std::vector<ReportImage> images = {};
  std::vector<ReportLink> links = {};
};

// The whole page.
struct ReportDocument {
  std::string title = {};                  // <title> and <h1>
  std::string subtitle = {};               // one line under the title (subject, date, version)
  std::string statusText = {};             // the overall outcome in plain words
  int status = 1;                          // 1 good, 2 warning, 3 bad (colour of the status box)
  std::vector<ReportMesh> meshes = {};     // the 3D view's objects
  std::vector<ReportMarker> markers = {};  // landmarks
  std::vector<ReportAxis> axes = {};       // A1–A5
  std::vector<std::string> hiddenLayers = {};  // layers whose toggle starts off
  Rigid3 scanFromBody = Rigid3::Identity();    // maps picked body points back to the scan (mm)
  std::string scanSha256 = {};                 // written into downloaded override files
  std::vector<ReportSection> sections = {};
};

// The page as HTML text.
std::string reportHtml(const ReportDocument& document);

// Writes the page atomically. Errors: OutputWriteFailed.
Status writeReportHtml(const std::filesystem::path& path, const ReportDocument& document);

// A copy of `mesh` reduced by vertex clustering on a grid until it has at most `maxFaces`
// faces (the 3D view does not need scanner resolution). Returns `mesh` unchanged if it is
// already small enough.
Mesh decimateForView(const Mesh& mesh, Eigen::Index maxFaces);

// Text helpers for the report's tables.
std::string htmlEscape(std::string_view text);
std::string base64Encode(std::string_view bytes);

}  // namespace exofit::pipeline
