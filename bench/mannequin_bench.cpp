// SPDX-License-Identifier: GPL-3.0-or-later
// Time and memory to make one mannequin: model (calibration and truth), level set, mesh.
// Prints the median of --repeat runs of each stage, CPU time and peak resident memory.
//
//   mannequin_bench [--resolution MM] [--repeat N] [--preset NAME] [--side left|right]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "exofit/mannequin/mannequin.h"

namespace {

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double median(std::vector<double> v) {
  std::ranges::sort(v);
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace exofit;
  mannequin::MannequinOptions o;
  std::string preset = "male_p50";
  int repeat = 3;
  o.resolutionMm = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--resolution")
      o.resolutionMm = std::stod(v), ++i;
    else if (a == "--repeat")
      repeat = std::stoi(v), ++i;
    else if (a == "--preset")
      preset = v, ++i;
    else if (a == "--side")
      o.side = v == "left" ? Side::Left : Side::Right, ++i;
    else {
      std::fprintf(stderr,
                   "usage: mannequin_bench [--resolution MM] [--repeat N] "
                   "[--preset NAME] [--side left|right]\n");
      return 2;
    }
  }
  auto body = mannequin::presetAnthropometry(preset);
  if (!body) {
    std::fprintf(stderr, "%s\n", body.error().message.c_str());
    return 2;
  }
  o.body = *body;
  std::vector<double> model, fill, mesh, tri, total, cpu;
  long long vertices = 0, faces = 0, active = 0;
  for (int r = 0; r < repeat; ++r) {
    const double cpu0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    auto m = mannequin::MannequinModel::build(o);
    const auto t1 = std::chrono::steady_clock::now();
    if (!m) {
      std::fprintf(stderr, "error: %s\n", m.error().message.c_str());
      return 4;
    }
    mannequin::MeshingStats stats;
    auto made = mannequin::meshMannequin(*m, o.resolutionMm, {}, &stats);
    const auto t2 = std::chrono::steady_clock::now();
    if (!made) {
      std::fprintf(stderr, "error: %s\n", made.error().message.c_str());
      return 4;
    }
    model.push_back(std::chrono::duration<double>(t1 - t0).count());
    fill.push_back(stats.fillSeconds);
    mesh.push_back(stats.meshSeconds);
    tri.push_back(stats.triangulateSeconds);
    total.push_back(std::chrono::duration<double>(t2 - t0).count());
    cpu.push_back(cpuSeconds() - cpu0);
    vertices = made->vertexCount();
    faces = made->faceCount();
    active = stats.activeVoxels;
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::printf("mannequin %s %s at %.2f mm, %d runs, %u hardware threads\n", preset.c_str(),
              std::string(sideName(o.side)).c_str(), o.resolutionMm, repeat,
              std::thread::hardware_concurrency());
  std::printf("  mesh: %lld vertices, %lld faces; %lld narrow-band voxels\n", vertices, faces,
              active);
  std::printf("  median wall s: model %.3f  level set %.3f  mesh %.3f  total %.3f\n", median(model),
              median(fill), median(mesh), median(total));
  std::printf("  median CPU s (all threads): %.3f\n", median(cpu));
  std::printf("  peak resident memory: %.0f MB\n", u.ru_maxrss / 1024.0);
  return 0;
}
