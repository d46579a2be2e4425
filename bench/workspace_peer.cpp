// SPDX-License-Identifier: GPL-3.0-or-later
// exofit's concave-hull volume side by side with the Python/SciPy peer (bench/paper_volume.py)
// on the same clouds and the same R (docs/performance.md, "Workspace volumes").
//   build/bench/exofit_bench_workspace_peer [SOURCE_DIR]
// For each cloud: exofit with the automatic R, exofit at that R (triangulation + filter),
// the peer at that R; prints volumes, their difference, kept cells, boundary faces, times.
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "exofit/workspace/concave_hull.h"
#include "test_clouds.h"

namespace {

using namespace exofit;
namespace fs = std::filesystem;

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU seconds of this process so far, all threads (the machine is shared: wall time alone
// depends on the others' load).
double cpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double loadAverage() {
  double load[1] = {0.0};
  return ::getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

nlohmann::json runPeer(const fs::path& script, const fs::path& cloud, double radius) {
  const std::string command = fmt::format("/usr/bin/python3 '{}' '{}' --alpha {:.17g} --json",
                                          script.string(), cloud.string(), radius);
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return nullptr;
  std::string out;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  if (::pclose(pipe) != 0) return nullptr;
  return nlohmann::json::parse(out, nullptr, false);
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path source = argc > 1 ? fs::path(argv[1]) : fs::path(EXOFIT_SOURCE_DIR);
  const fs::path script = source / "bench" / "paper_volume.py";
  const fs::path dir = fs::temp_directory_path() / "exofit_workspace_peer";
  fs::create_directories(dir);
  struct Case {
    std::string name;
    Vertices points;
  };
  std::vector<Case> cases;
  cases.push_back({"ball r300 1e5", test::sampleBall(100000, 300.0, test::Boundary::Sampled)});
  cases.push_back(
      {"torus 100/40 1e5", test::sampleTorus(100000, 100.0, 40.0, test::Boundary::Sampled)});
  cases.push_back({"ball r300 1e6", test::sampleBall(1000000, 300.0, test::Boundary::Sampled)});
  fmt::print(
      "| cloud | points | R (auto) mm | exofit m³ | peer m³ | rel. diff | kept cells exofit/peer | "
      "boundary faces exofit/peer | exofit auto-R s (cpu) | exofit fixed-R s (cpu) | peer s (cpu) "
      "| peer/exofit wall (cpu) | load |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const fs::path file = dir / (std::to_string(c.points.rows()) + ".f64");
    {
      std::ofstream out(file, std::ios::binary);
      for (Eigen::Index i = 0; i < c.points.rows(); ++i)
        out.write(reinterpret_cast<const char*>(c.points.row(i).data()), 3 * sizeof(double));
    }
    const double load = loadAverage();
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpuSeconds();
    Result<workspace::Hull> automatic = workspace::computeConcaveHull(c.points);
    const double tAuto = seconds(t0), cAuto = cpuSeconds() - c0;
    if (!automatic) {
      fmt::print(stderr, "{}: {}\n", c.name, automatic.error().message);
      return 1;
    }
    t0 = std::chrono::steady_clock::now();
    c0 = cpuSeconds();
    Result<workspace::Hull> fixed = workspace::computeConcaveHull(
        c.points,
        {.alphaRadiusMm = automatic->alphaRadiusMm, .surface = workspace::HullSurface::Skip});
    const double tFixed = seconds(t0), cFixed = cpuSeconds() - c0;
    const nlohmann::json peer = runPeer(script, file, automatic->alphaRadiusMm);
    if (peer.is_discarded() || peer.is_null()) {
      fmt::print(stderr, "{}: the peer failed (is python3-scipy installed?)\n", c.name);
      return 1;
    }
    const double ours = fixed->volumeMm3, theirs = peer["volume_mm3"].get<double>();
    const double tPeer = peer["total_s"].get<double>(), cPeer = peer["cpu_s"].get<double>();
    fmt::print(
        "| {} | {} | {:.3f} | {:.6f} | {:.6f} | {:.2e} | {}/{} | {}/{} | {:.2f} ({:.2f}) | {:.2f} "
        "({:.2f}) | {:.2f} ({:.2f}) | {:.1f} ({:.1f}) | {:.1f} |\n",
        c.name, c.points.rows(), automatic->alphaRadiusMm, ours * 1e-9, theirs * 1e-9,
        (theirs - ours) / ours, fixed->keptCells, peer["cells"].get<long>(),
        automatic->topology.faces, peer["boundary_faces"].get<long>(), tAuto, cAuto, tFixed, cFixed,
        tPeer, cPeer, tPeer / tFixed, cPeer / cFixed, load);
    std::fflush(stdout);
    fs::remove(file);
  }
  return 0;
}
