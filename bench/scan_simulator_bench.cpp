// SPDX-License-Identifier: GPL-3.0-or-later
// Time and peak memory of one simulated scan of a body-sized mesh (an analytic upper body: torso
// cut below the waist, neck, head, right arm abducted 35° with the elbow bent 90°, left arm
// hanging 5 mm beside the torso). Prints the figures recorded in docs/performance.md.
//
//   build/bench/scan_simulator_bench [SPACING_MM] [NOISE_MM]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>

#include "exofit/core/mesh_validation.h"
#include "exofit/mannequin/scan_simulator.h"
#include "implicit_bodies.h"

namespace {

using namespace exofit;

Mesh analyticUpperBody() {
  const double abduction = 35.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d gh(190, 0, 120);
  const Eigen::Vector3d elbow =
      gh + 300.0 * Eigen::Vector3d(std::sin(abduction), 0, -std::cos(abduction));
  const auto body = test::unionOf({
      test::capsuleDistance({-60, 0, -320}, {-60, 0, 130}, 120),
      test::capsuleDistance({60, 0, -320}, {60, 0, 130}, 120),
      test::capsuleDistance({0, 0, 150}, {0, 0, 260}, 55),
      test::sphereDistance({0, 10, 340}, 95),
      test::capsuleDistance(gh, elbow, 45),
      test::capsuleDistance(elbow, elbow + Eigen::Vector3d(0, 260, 0), 35),
      test::capsuleDistance({-225, 0, 110}, {-230, 0, -420}, 40),
  });
  // Cut below the waist.
  const test::SignedDistance cut = [body](const Eigen::Vector3d& p) {
    return std::max(body(p), -300.0 - p.z());
  };
  return test::meshSignedDistance(cut, {-300, -150, -310}, {400, 420, 450}, 4.0);
}

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  const double spacing = argc > 1 ? std::atof(argv[1]) : 2.0;
  const double noise = argc > 2 ? std::atof(argv[2]) : 1.0;
  const Mesh body = analyticUpperBody();
  SubjectTruth truth;
  truth.side = Side::Right;
  truth.joints = {.scMm = {20, 60, 150},
                  .ghMm = {190, 0, 120},
                  .elbowMm = {362, 0, -126},
                  .wristMm = {362, 260, -126}};

  mannequin::ScanSimulatorOptions options;
  options.spacingMm = spacing;
  options.noiseMm = noise;
  const double cpu0 = cpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  const auto scan = mannequin::simulateScan(body, truth, options);
  const double wall = seconds(std::chrono::steady_clock::now() - t0);
  const double cpu = cpuSeconds() - cpu0;
  if (!scan) {
    std::fprintf(stderr, "scan_simulator_bench: %s\n", scan.error().message.c_str());
    return 1;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const mannequin::ScanSimulationReport& r = scan->report;
  const ValidationReport v = validateMesh(scan->mesh);
  std::printf("body: %lld vertices, %lld faces, %.3f m² (analytic upper body)\n",
              (long long)body.vertexCount(), (long long)body.faceCount(), r.inputAreaMm2 * 1e-6);
  std::printf(
      "spacing %.2f mm, noise %.2f mm: %d views, %.2f M rays, %.2f M range samples, "
      "%.2f M fused voxels\n",
      spacing, noise, r.views, r.raysCast * 1e-6, r.rangeSamples * 1e-6, r.fusedVoxels * 1e-6);
  std::printf(
      "scan: %lld vertices, %lld faces, %d piece(s), %zu boundary loop(s), %.1f %% of the "
      "body's area, %lld non-manifold edges\n",
      (long long)scan->mesh.vertexCount(), (long long)scan->mesh.faceCount(), v.components,
      v.boundaryLoops.size(), 100.0 * r.surfaceAreaMm2 / r.inputAreaMm2,
      (long long)v.nonManifoldEdges);
  std::printf("boundary loops (edges):");
  for (const BoundaryLoop& loop : v.boundaryLoops) std::printf(" %d", loop.edgeCount);
  std::printf("\n");
  std::printf("time: %.1f s wall, %.1f s CPU; peak memory %.0f MB\n", wall, cpu,
              double(usage.ru_maxrss) / 1024.0);
  return 0;
}
