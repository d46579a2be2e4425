// SPDX-License-Identifier: GPL-3.0-or-later
// Landmark detection on a finely meshed body: a scan is subdivided (1→4 triangles, midpoints)
// until it has at least --vertices vertices, then detected --runs times. Prints wall time per
// run and the process's peak resident memory.
//
//   exofit_bench_landmarks SCAN [--vertices 500000] [--runs 3] [--units m]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "exofit/io/mesh_io.h"
#include "exofit/landmarks/detect_landmarks.h"

namespace {

using namespace exofit;

Mesh subdivide(const Mesh& m) {
  std::map<std::pair<int, int>, int> mid;
  std::vector<Eigen::Vector3d> v;
  for (Eigen::Index i = 0; i < m.vertexCount(); ++i) v.push_back(m.vertices.row(i).transpose());
  const auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back(0.5 * (v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]));
    const int id = static_cast<int>(v.size()) - 1;
    mid[key] = id;
    return id;
  };
  Mesh out;
  out.faces.resize(4 * m.faceCount(), 3);
  for (Eigen::Index f = 0; f < m.faceCount(); ++f) {
    const int a = m.faces(f, 0), b = m.faces(f, 1), c = m.faces(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.faces.row(4 * f) << a, ab, ca;
    out.faces.row(4 * f + 1) << ab, b, bc;
    out.faces.row(4 * f + 2) << ca, bc, c;
    out.faces.row(4 * f + 3) << ab, bc, ca;
  }
  out.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    out.vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: exofit_bench_landmarks SCAN [--vertices N] [--runs N] [--units U]\n");
    return 2;
  }
  long target = 500000;
  int runs = 3;
  io::MeshReadOptions read;
  read.requireManifold = false;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--vertices") target = std::atol(argv[i + 1]);
    if (k == "--runs") runs = std::atoi(argv[i + 1]);
    if (k == "--units") read.units = parseUnit(argv[i + 1]);
  }
  auto loaded = io::readMesh(argv[1], read);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().message.c_str());
    return 3;
  }
  Mesh mesh = loaded->mesh;
  while (mesh.vertexCount() < target) mesh = subdivide(mesh);
  std::printf("mesh: %ld vertices, %ld triangles\n", static_cast<long>(mesh.vertexCount()),
              static_cast<long>(mesh.faceCount()));
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto found = landmarks::detectLandmarks(mesh);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!found) {
      std::fprintf(stderr, "detection failed: %s\n", found.error().message.c_str());
      return 4;
    }
    std::printf("run %d: %.2f s\n", r + 1, s);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak resident memory: %.0f MB\n", usage.ru_maxrss / 1024.0);
  return 0;
}
