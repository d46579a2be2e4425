// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/report_html.h"

#include <fmt/format.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "exofit/core/atomic_file.h"
#include "report_assets.h"

namespace exofit::pipeline {

using nlohmann::json;

std::string htmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64Encode(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

Mesh decimateForView(const Mesh& mesh, Eigen::Index maxFaces) {
  if (mesh.faceCount() <= maxFaces || mesh.vertexCount() == 0) return mesh;
  const Eigen::AlignedBox3d box = boundingBox(mesh.vertices);
  // Faces scale with the inverse square of the cell size: start from that estimate and grow.
  const double area = surfaceArea(mesh);
  double cell = std::sqrt(2.0 * area / static_cast<double>(maxFaces)) * 0.7;
  for (int attempt = 0; attempt < 12; ++attempt, cell *= 1.25) {
    std::unordered_map<std::uint64_t, int> cellIndex;
    std::vector<Eigen::Vector3d> sums;
    std::vector<int> counts;
    std::vector<int> remap(static_cast<size_t>(mesh.vertexCount()));
    for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v) {
      const Eigen::Vector3d p = mesh.vertices.row(v).transpose();
      const Eigen::Vector3d q = ((p - box.min()) / cell).array().floor();
      const std::uint64_t key = (static_cast<std::uint64_t>(q.x()) << 42) |
                                (static_cast<std::uint64_t>(q.y()) << 21) |
                                static_cast<std::uint64_t>(q.z());
      auto [it, inserted] = cellIndex.try_emplace(key, static_cast<int>(sums.size()));
      if (inserted) {
        sums.push_back(Eigen::Vector3d::Zero());
        counts.push_back(0);
      }
      sums[static_cast<size_t>(it->second)] += p;
      ++counts[static_cast<size_t>(it->second)];
      remap[static_cast<size_t>(v)] = it->second;
    }
    std::vector<Eigen::Vector3i> faces;
    for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
      const int a = remap[static_cast<size_t>(mesh.faces(f, 0))];
      const int b = remap[static_cast<size_t>(mesh.faces(f, 1))];
      const int c = remap[static_cast<size_t>(mesh.faces(f, 2))];
      if (a != b && b != c && a != c) faces.emplace_back(a, b, c);
    }
    if (static_cast<Eigen::Index>(faces.size()) > maxFaces) continue;
    Mesh out;
    out.vertices.resize(static_cast<Eigen::Index>(sums.size()), 3);
    for (size_t i = 0; i < sums.size(); ++i)
      out.vertices.row(static_cast<Eigen::Index>(i)) = sums[i] / counts[i];
    out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t i = 0; i < faces.size(); ++i)
      out.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
    return removeUnreferencedVertices(out);
  }
  return mesh;
}

namespace {

std::string float32Base64(const Vertices& v) {
  std::string bytes(static_cast<size_t>(v.size()) * sizeof(float), '\0');
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(v(i, k));
      std::memcpy(bytes.data() + (static_cast<size_t>(i) * 3 + static_cast<size_t>(k)) * 4, &f, 4);
    }
  return base64Encode(bytes);
}

std::string uint32Base64(const Faces& faces) {
  std::string bytes(static_cast<size_t>(faces.size()) * sizeof(std::uint32_t), '\0');
  for (Eigen::Index i = 0; i < faces.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint32_t>(faces(i, k));
      std::memcpy(bytes.data() + (static_cast<size_t>(i) * 3 + static_cast<size_t>(k)) * 4, &u, 4);
    }
  return base64Encode(bytes);
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string viewerData(const ReportDocument& d) {
  json meshes = json::array();
  for (const ReportMesh& m : d.meshes) {
    json item = {{"name", m.name},
                 {"layer", m.layer},
                 {"color", m.color},
                 {"opacity", m.opacity},
                 {"pickable", m.pickable},
                 {"kind", m.geometry == ReportGeometry::Points ? "points" : "surface"},
                 {"pointSize", m.pointSizeMm},
                 {"positions", float32Base64(m.mesh.vertices)}};
    if (m.geometry == ReportGeometry::Surface) item["indices"] = uint32Base64(m.mesh.faces);
    meshes.push_back(std::move(item));
  }
  json landmarks = json::object();
  for (const ReportMarker& m : d.markers)
    landmarks[m.name] = {
        {"position", vec(m.positionMm)}, {"color", m.color}, {"overridable", m.overridable}};
  json axes = json::array();
  for (const ReportAxis& a : d.axes)
    axes.push_back({{"name", a.name},
                    {"point", vec(a.pointMm)},
                    {"direction", vec(a.direction)},
                    {"halfLength", a.halfLengthMm},
                    {"color", a.color}});
  json scanFromBody = json::array();  // row-major 4×4
  const Eigen::Matrix4d m = d.scanFromBody.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) scanFromBody.push_back(m(r, c));
  json overrideTemplate = {{"schema", "exofit.landmark_overrides"},
                           {"schema_version", 1},
                           {"units", "mm"},
                           {"frame", "scan"}};
  if (!d.scanSha256.empty()) overrideTemplate["scan_sha256"] = d.scanSha256;
  const json data = {{"meshes", meshes},
                     {"landmarks", landmarks},
                     {"axes", axes},
                     {"hiddenLayers", d.hiddenLayers},
                     {"scanFromBody", scanFromBody},
                     {"overrideTemplate", overrideTemplate}};
  std::string text = data.dump();
  // "</" cannot appear inside a <script> element; "<\/" is the same JSON string.
  std::string safe;
  safe.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += text[i];
    }
  }
  return safe;
}

std::string scriptSafe(std::string_view js) {
  std::string out(js);
  for (size_t at = out.find("</script"); at != std::string::npos; at = out.find("</script", at))
    out.replace(at, 2, "<\\/");
  return out;
}

const char* statusClass(int status) {
  switch (status) {
    case 1:
      return "good";
    case 2:
      return "warn";
    case 3:
      return "bad";
    default:
      return "plain";
  }
}

void appendTable(std::string& html, const ReportTable& t) {
  html += "<table>";
  if (!t.caption.empty()) html += "<caption>" + htmlEscape(t.caption) + "</caption>";
  if (!t.header.empty()) {
    html += "<thead><tr>";
    for (const std::string& h : t.header) html += "<th>" + htmlEscape(h) + "</th>";
    html += "</tr></thead>";
  }
  html += "<tbody>";
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const int status = r < t.rowStatus.size() ? t.rowStatus[r] : 0;
    html += fmt::format("<tr class=\"{}\">", statusClass(status));
    for (const std::string& cell : t.rows[r]) html += "<td>" + htmlEscape(cell) + "</td>";
    html += "</tr>";
  }
  html += "</tbody></table>\n";
}

void appendSection(std::string& html, const ReportSection& s) {
  html += fmt::format("<section id=\"{}\"><h2>{}</h2>\n", htmlEscape(s.id), htmlEscape(s.heading));
  for (const std::string& p : s.paragraphs) html += "<p>" + htmlEscape(p) + "</p>\n";
  if (!s.images.empty()) {
    html += "<div class=\"figures\">";
    for (const ReportImage& img : s.images) {
      html += "<figure>";
      const std::string uri =
          fmt::format("data:{};base64,{}", img.mimeType, base64Encode(img.bytes));
      if (!img.linkHref.empty()) html += "<a href=\"" + htmlEscape(img.linkHref) + "\">";
      html += fmt::format("<img src=\"{}\" alt=\"{}\">", uri, htmlEscape(img.caption));
      if (!img.linkHref.empty()) html += "</a>";
      html += "<figcaption>" + htmlEscape(img.caption) + "</figcaption></figure>";
    }
    html += "</div>\n";
  }
  for (const ReportTable& t : s.tables) appendTable(html, t);
  if (!s.links.empty()) {
    html += "<ul class=\"files\">";
    for (const ReportLink& l : s.links) {
      html += fmt::format("<li><a href=\"{}\">{}</a>", htmlEscape(l.href), htmlEscape(l.label));
      if (!l.note.empty()) html += " <span class=\"note\">" + htmlEscape(l.note) + "</span>";
      html += "</li>";
    }
    html += "</ul>\n";
  }
  html += "</section>\n";
}

}  // namespace

std::string reportHtml(const ReportDocument& d) {
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + htmlEscape(d.title) + "</title>\n<style>\n";
  html += assets::kReportCss;
  html += "</style></head><body>\n<header><h1>" + htmlEscape(d.title) + "</h1>";
  if (!d.subtitle.empty()) html += "<p class=\"subtitle\">" + htmlEscape(d.subtitle) + "</p>";
  html += fmt::format("<p class=\"status {}\" id=\"overall-status\">{}</p>", statusClass(d.status),
                      htmlEscape(d.statusText));
  html += "<nav><a href=\"#view\">3D view</a>";
  for (const ReportSection& s : d.sections)
    html += fmt::format(" <a href=\"#{}\">{}</a>", htmlEscape(s.id), htmlEscape(s.heading));
  html += "</nav></header>\n<main>\n";
  html +=
      "<section id=\"view\"><h2>3D view</h2>\n"
      "<p>Drag to turn, scroll to zoom, right-drag to pan. Body frame: x to the subject's right, "
      "y forward, z up; millimetres.</p>\n"
      "<div id=\"viewer\"><div class=\"viewer-side\"><fieldset class=\"viewer-toggles\">"
      "<legend>Show</legend></fieldset>\n"
      "<fieldset class=\"override\"><legend>Correct a landmark</legend>"
      "<label><input type=\"checkbox\" class=\"override-mode\"> pick mode</label>"
      "<label>landmark <select class=\"override-landmark\"></select></label>"
      "<p class=\"hint\">Tick pick mode, choose the landmark, click its true place on the scan. "
      "Then download the file and re-run <code>exofit design SCAN --out DIR --override "
      "override.json</code>: only what depends on the moved landmarks is recomputed.</p>"
      "<button type=\"button\" class=\"override-download\">Download override.json</button>"
      "<p class=\"override-status\">No landmark moved.</p></fieldset></div>\n"
      "<div class=\"viewer-canvas\"></div></div>\n"
      "<noscript>The 3D view needs JavaScript.</noscript></section>\n";
  for (const ReportSection& s : d.sections) appendSection(html, s);
  html += "</main>\n<script type=\"application/json\" id=\"exofit-data\">";
  html += viewerData(d);
  html += "</script>\n<script>\n";
  html += scriptSafe(assets::kViewerJs);
  html += "\n</script>\n</body></html>\n";
  return html;
}

Status writeReportHtml(const std::filesystem::path& path, const ReportDocument& document) {
  return writeFileAtomically(path, reportHtml(document));
}

}  // namespace exofit::pipeline
