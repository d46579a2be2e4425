// SPDX-License-Identifier: GPL-3.0-or-later
// Read + validate benchmark of io (issue 2): a finely tessellated torus of about N triangles is
// written as binary STL and binary PLY, then every (file, reader) pair is read in a fresh child
// process so that peak memory (VmHWM) of one run does not mix with another's.
//
//   exofit_bench_io [--triangles N] [--runs R] [--dir DIR]
//
// Prints one row per pair: median wall and CPU time of readMesh (read, unit inference and
// validation), the CPU time of validateMesh alone, peak resident memory (VmHWM), the resident
// memory before reading (shared libraries), and peak memory over the file size. On a shared
// machine the CPU column is the one to compare; wall time includes waiting for a core.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "exofit/core/mesh_validation.h"
#include "exofit/io/mesh_io.h"

namespace {

namespace fs = std::filesystem;
using exofit::Mesh;

// Resident-set figures of this process from /proc/self/status, in KiB.
long statusKiB(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key));
  return -1;
}

double cpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// Torus of major radius 600 mm and minor radius 200 mm with 2·rings·sides triangles.
Mesh torus(int rings, int sides) {
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(rings) * sides, 3);
  m.faces.resize(2 * static_cast<Eigen::Index>(rings) * sides, 3);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const double u = 2 * std::numbers::pi * i / rings, v = 2 * std::numbers::pi * j / sides;
      m.vertices.row(static_cast<Eigen::Index>(i) * sides + j)
          << (600 + 200 * std::cos(v)) * std::cos(u),
          (600 + 200 * std::cos(v)) * std::sin(u), 200 * std::sin(v);
    }
  auto id = [&](int i, int j) { return (i % rings) * sides + (j % sides); };
  Eigen::Index f = 0;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      m.faces.row(f++) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      m.faces.row(f++) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  return m;
}

// Child: one measured read, printed as "wall cpu peakKiB baselineKiB vertices faces validate".
int child(const std::string& path, const std::string& reader) {
  const long baseline = statusKiB("VmRSS:");
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpuSeconds();
  long vertices = 0, faces = 0;
  double validateSeconds = 0;
  if (reader == "auto" || reader == "assimp") {
    exofit::io::MeshReadOptions options;
    options.reader =
        reader == "auto" ? exofit::io::MeshReader::Auto : exofit::io::MeshReader::Assimp;
    const auto loaded = exofit::io::readMesh(path, options);
    if (!loaded) {
      std::fprintf(stderr, "%s\n", loaded.error().message.c_str());
      return 1;
    }
    vertices = loaded->mesh.vertexCount();
    faces = loaded->mesh.faceCount();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpuSeconds() - c0;
    const long peak = statusKiB("VmHWM:");
    // The validation share (CPU), timed on its own after the peak was taken.
    const double v0 = cpuSeconds();
    const exofit::ValidationReport again = exofit::validateMesh(loaded->mesh);
    validateSeconds = cpuSeconds() - v0;
    std::printf("%.4f %.4f %ld %ld %ld %ld %.4f %d\n", wall, cpu, peak, baseline, vertices, faces,
                validateSeconds, again.closed ? 1 : 0);
    return 0;
  }
  // assimp alone, for the record: plain import, or import with its own vertex joining.
  Assimp::Importer importer;
  const unsigned flags =
      reader == "assimp-join" ? aiProcess_JoinIdenticalVertices | aiProcess_DropNormals : 0u;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (!scene || scene->mNumMeshes == 0) {
    std::fprintf(stderr, "%s\n", importer.GetErrorString());
    return 1;
  }
  vertices = scene->mMeshes[0]->mNumVertices;
  faces = scene->mMeshes[0]->mNumFaces;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%.4f %.4f %ld %ld %ld %ld 0 0\n", wall, cpuSeconds() - c0, statusKiB("VmHWM:"),
              baseline, vertices, faces);
  return 0;
}

struct Sample {
  double wall = 0, cpu = 0, validate = 0;
  long peakKiB = 0, baselineKiB = 0, vertices = 0, faces = 0;
};

bool runChild(const char* self, const fs::path& file, const std::string& reader, Sample& out) {
  int pipeFd[2];
  if (pipe(pipeFd) != 0) return false;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipeFd[1], STDOUT_FILENO);
    close(pipeFd[0]);
    execl(self, self, "--child", file.c_str(), reader.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(pipeFd[1]);
  std::string text;
  char buffer[256];
  for (ssize_t n; (n = read(pipeFd[0], buffer, sizeof buffer)) > 0;) text.append(buffer, n);
  close(pipeFd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return false;
  int closed = 0;
  return std::sscanf(text.c_str(), "%lf %lf %ld %ld %ld %ld %lf %d", &out.wall, &out.cpu,
                     &out.peakKiB, &out.baselineKiB, &out.vertices, &out.faces, &out.validate,
                     &closed) == 8;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--child") return child(argv[2], argv[3]);
  long triangles = 1'000'000;
  int runs = 3;
  fs::path dir;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--triangles")
      triangles = std::atol(argv[i + 1]);
    else if (flag == "--runs")
      runs = std::max(1, std::atoi(argv[i + 1]));
    else if (flag == "--dir")
      dir = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: %s [--triangles N] [--runs R] [--dir DIR]\n", argv[0]);
      return 2;
    }
  }
  const bool ownDir = dir.empty();
  if (ownDir) {
    std::string pattern = (fs::temp_directory_path() / "exofit_bench_io_XXXXXX").string();
    if (!mkdtemp(pattern.data())) return 1;
    dir = pattern;
  }
  const int sides = std::max(3, static_cast<int>(std::lround(std::sqrt(triangles / 4.0))));
  const int rings = std::max(3, static_cast<int>(std::lround(triangles / (2.0 * sides))));
  const Mesh mesh = torus(rings, sides);
  const std::string selfPath = fs::read_symlink("/proc/self/exe").string();
  std::printf("torus: %ld vertices, %ld triangles; %d runs per row, median shown\n",
              static_cast<long>(mesh.vertexCount()), static_cast<long>(mesh.faceCount()), runs);
  std::printf("in-memory mesh (double xyz + int faces): %.1f MiB\n",
              (mesh.vertexCount() * 24.0 + mesh.faceCount() * 12.0) / 1048576.0);
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) > 0) std::printf("load average at start: %.2f\n", load[0]);
  std::printf("%-6s %-18s %9s %8s %9s %9s %9s %10s %8s\n", "file", "reader", "size MiB", "wall s",
              "cpu s", "valid cpu", "peak MiB", "base MiB", "peak/size");
  int failures = 0;
  for (const char* ext : {"stl", "ply"}) {
    const fs::path file = dir / (std::string("torus.") + ext);
    if (const auto st = exofit::io::writeMesh(file, mesh); !st) {
      std::fprintf(stderr, "%s\n", st.error().message.c_str());
      return 1;
    }
    const double sizeMiB = static_cast<double>(fs::file_size(file)) / 1048576.0;
    // auto: exofit's binary readers; assimp: readMesh through assimp; the last two are assimp's
    // import alone and with its own vertex joining (STL), for the comparison.
    std::vector<std::string> readers{"auto", "assimp", "assimp-import-only"};
    if (std::string(ext) == "stl") readers.push_back("assimp-join");
    for (const std::string& reader : readers) {
      std::vector<double> wall, cpu, validate, peak, base;
      for (int r = 0; r < runs; ++r) {
        Sample s;
        if (!runChild(selfPath.c_str(), file, reader, s)) {
          std::fprintf(stderr, "%s with %s failed\n", file.c_str(), reader.c_str());
          ++failures;
          break;
        }
        wall.push_back(s.wall);
        cpu.push_back(s.cpu);
        validate.push_back(s.validate);
        peak.push_back(static_cast<double>(s.peakKiB) / 1024.0);
        base.push_back(static_cast<double>(s.baselineKiB) / 1024.0);
      }
      if (wall.empty()) continue;
      std::printf("%-6s %-18s %9.1f %8.3f %9.3f %9.3f %9.1f %10.1f %8.2f\n", ext, reader.c_str(),
                  sizeMiB, median(wall), median(cpu), median(validate), median(peak), median(base),
                  median(peak) / sizeMiB);
    }
    fs::remove(file);
  }
  if (ownDir) fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
