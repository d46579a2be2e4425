// SPDX-License-Identifier: GPL-3.0-or-later
// Time and peak memory of cadgen for one subject: the skin closure and every serial part
// (back plate, links with joint bosses, A3 sliding ring, forearm cuff, wrist bracelet) meshed,
// repaired, gated and fit-checked at VOXEL_MM, on the synthetic subject of the cadgen tests;
// then the scissors links of the [C19] prototype (α 35°, β 8°, n 2, r 60 mm) with the mesh
// interference check. Prints the figures recorded in docs/performance.md, and each part's gate.
//
//   build/bench/cadgen_parts_bench [VOXEL_MM] [SCISSORS_VOXEL_MM]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/mesh_queries.h"
#include "exofit/cadgen/part_gate.h"
#include "synthetic_body.h"

namespace {

using namespace exofit;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// With EXOFIT_BENCH_DETAIL set: where the thinnest walls of a failed part lie, relative to
// each joint axis (distance from the axis, axial coordinate), to find their cause.
void printThinnest(const Mesh& mesh, const AxisSet* axes) {
  const cadgen::ThicknessSamples t = cadgen::measureThickness(mesh);
  std::vector<std::size_t> order(t.wallMm.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::partial_sort(order.begin(), order.begin() + std::min<std::size_t>(6, order.size()),
                    order.end(), [&](auto a, auto b) { return t.wallMm[a] < t.wallMm[b]; });
  for (std::size_t k = 0; k < std::min<std::size_t>(6, order.size()); ++k) {
    const Eigen::Index f = Eigen::Index(order[k]);
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0)),
                          b = mesh.vertices.row(mesh.faces(f, 1)),
                          c = mesh.vertices.row(mesh.faces(f, 2));
    const Eigen::Vector3d p = (a + b + c) / 3.0, n = (b - a).cross(c - a).normalized();
    std::printf("      %.2f mm at (%.1f %.1f %.1f) n (%.2f %.2f %.2f)", t.wallMm[order[k]], p.x(),
                p.y(), p.z(), n.x(), n.y(), n.z());
    if (axes) {
      int i = 1;
      for (const Axis* ax : {&axes->a1, &axes->a2, &axes->a4, &axes->a5}) {
        const Eigen::Vector3d d = ax->direction.normalized(), v = p - ax->pointMm;
        const double z = v.dot(d);
        std::printf(" A%d[r %.1f z %.1f n·a %.2f]", i == 3 ? 4 : (i == 4 ? 5 : i),
                    (v - z * d).norm(), z, n.dot(d));
        ++i;
      }
    }
    std::printf("\n");
    if (k == 0 && std::getenv("EXOFIT_BENCH_SECTION")) {
      // The cross-section through the thinnest face, in the plane of its normal n and the
      // direction m ⟂ n nearest to the first principal axis of the nearby vertices.
      const Eigen::Vector3d m = n.unitOrthogonal(), l = n.cross(m);
      for (const Eigen::Vector3d& side : {m, l}) {
        const Eigen::Vector3d other = n.cross(side);
        std::printf("      section (n, %s):", &side == &m ? "m" : "l");
        for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
          const Eigen::Vector3d q = Eigen::Vector3d(mesh.vertices.row(v)) - p;
          if (std::abs(q.dot(other)) < 0.35 && q.norm() < 8.0)
            std::printf(" (%.1f,%.1f)", q.dot(side), q.dot(n));
        }
        std::printf("\n");
      }
    }
  }
}

void printParts(const cadgen::PartSet& set, const AxisSet* axes = nullptr) {
  for (const cadgen::GeneratedPart& p : set.parts) {
    const PartRecord& r = p.record;
    const GateCheck* f = r.gate.firstFailure();
    std::printf("  %-20s %-6s %8zu faces  wall %5.2f mm", r.name.c_str(),
                r.gate.passed() ? "ok" : "FAILED", std::size_t(p.mesh.faces.rows()),
                r.gate.minWallMm.value_or(0.0));
    if (r.fit)
      std::printf("  fit mean %.2f p5 %.2f p95 %.2f mm, %.1f %% within", r.fit->meanMm, r.fit->p5Mm,
                  r.fit->p95Mm, 100.0 * r.fit->fractionWithinTolerance);
    if (f) std::printf("\n      first failure: %s", f->detail.c_str());
    std::printf("\n");
    if (f && std::getenv("EXOFIT_BENCH_DETAIL")) {
      for (const std::string& note : r.notes) std::printf("      note: %s\n", note.c_str());
      printThinnest(p.mesh, axes);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const double voxel = argc > 1 ? std::atof(argv[1]) : 0.5;
  const double scissorsVoxel = argc > 2 ? std::atof(argv[2]) : 0.3;
  if (!(voxel > 0.0) || !(scissorsVoxel > 0.0)) {
    std::fprintf(stderr, "usage: cadgen_parts_bench [VOXEL_MM] [SCISSORS_VOXEL_MM]\n");
    return 2;
  }
  const test::SyntheticSubject subject = test::syntheticSubject();
  std::printf("subject: synthetic right arm, %zu faces; voxel %.2f mm\n",
              std::size_t(subject.skin.faces.rows()), voxel);

  const double cpu0 = cpuSeconds();
  const auto t0 = Clock::now();
  Result<cadgen::SkinSurface> skin = cadgen::buildSkinSurface(subject.skin);
  if (!skin) {
    std::fprintf(stderr, "skin: %s\n", skin.error().message.c_str());
    return 4;
  }
  const auto t1 = Clock::now();
  Result<cadgen::PartSet> set = cadgen::generateParts(*skin, subject.layout, {.voxelMm = voxel});
  const auto t2 = Clock::now();
  if (!set) {
    std::fprintf(stderr, "parts: %s\n", set.error().message.c_str());
    return 4;
  }
  const double cpu1 = cpuSeconds();
  std::printf(
      "serial part set: skin %.2f s, parts %.2f s, total %.2f s wall, %.2f s CPU; "
      "peak RSS %.0f MB\n",
      seconds(t0, t1), seconds(t1, t2), seconds(t0, t2), cpu1 - cpu0, peakRssMb());
  printParts(*set, &subject.layout.axes);

  if (std::getenv("EXOFIT_BENCH_SERIAL_ONLY")) return 0;

  cadgen::ScissorsDesign prototype;  // [C19]: α 35°, β 8°, n 2, inner radius 60 mm
  const auto t3 = Clock::now();
  Result<cadgen::PartSet> ssm = cadgen::generateScissorsParts(
      prototype, {0.0, 0.5 * std::numbers::pi, 0.0}, {.voxelMm = scissorsVoxel});
  const auto t4 = Clock::now();
  if (!ssm) {
    std::fprintf(stderr, "scissors: %s\n", ssm.error().message.c_str());
    return 4;
  }
  const ScissorsReport& r = *ssm->manifest.scissors;
  std::printf(
      "scissors parts (voxel %.2f mm) with mesh interference: %.2f s wall, %.2f s CPU; "
      "peak RSS %.0f MB\n",
      scissorsVoxel, seconds(t3, t4), cpuSeconds() - cpu1, peakRssMb());
  std::printf("  first contacts θ2 %.2f° / %.2f° vs formulas %.2f° / %.2f°\n",
              r.theta2MinContactDeg.value_or(-1.0), r.theta2MaxContactDeg.value_or(-1.0),
              r.theta2MinFormulaDeg, r.theta2MaxFormulaDeg);
  printParts(*ssm);
  return 0;
}
