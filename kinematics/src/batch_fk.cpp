// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/batch_fk.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <thread>

#include "exofit/kinematics/forward_kinematics.h"

namespace exofit::kinematics {

namespace {

// Below this many poses a sweep runs on the calling thread (starting threads costs ~50 µs).
constexpr std::size_t kMinPosesPerThread = 1 << 14;

// Sines and cosines of one joint's samples.
struct SampleTrig {
  std::vector<double> s, c;
  explicit SampleTrig(const std::vector<double>& angles) : s(angles.size()), c(angles.size()) {
    for (std::size_t i = 0; i < angles.size(); ++i) {
      s[i] = std::sin(angles[i]);
      c[i] = std::cos(angles[i]);
    }
  }
};

int workerCount(int requested, std::size_t poses) {
  const int hardware = std::max(1u, std::thread::hardware_concurrency());
  const int wanted = requested > 0 ? requested : hardware;
  const auto byWork = static_cast<int>(std::max<std::size_t>(1, poses / kMinPosesPerThread));
  return std::max(1, std::min(wanted, byWork));
}

// Runs body(begin, end) over [0, count) split into `workers` contiguous blocks.
template <class Body>
void parallelBlocks(std::size_t count, int workers, const Body& body) {
  if (workers <= 1 || count < 2) {
    body(std::size_t{0}, count);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  const std::size_t step = (count + static_cast<std::size_t>(workers) - 1) / workers;
  for (int w = 1; w < workers; ++w) {
    const std::size_t begin = std::min(count, step * static_cast<std::size_t>(w));
    const std::size_t end = std::min(count, begin + step);
    if (begin < end) pool.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(0, std::min(count, step));
  for (std::thread& t : pool) t.join();
}

// The closed form on a grid. Every variant writes ⁰P = L(γ1, γ2)·(A, B, C) + o(γ1, γ2)
// (arm_terms.h), and (A, B, C) = K(γ3, γ4)·(1, c5, s5): A = c3·d3 + m·c3·c5 − m·s3·c4·s5,
// B = s3·d3 + m·s3·c5 + m·c3·c4·s5, C = m·s4·s5 ([PM18] eqs. 6–8). So each point is
// Q·(1, c5, s5) + o with Q = L·K fixed over the innermost γ5 loop: six multiply-adds a pose.
void closedFormGrid(const ExoskeletonModel& model, const JointGrid& grid, double* out,
                    int workers) {
  const ChainDimensions& d = model.dimensions();
  std::array<std::vector<double>, kJointCount> samples = grid.samplesRad;
  if (model.variant() == Variant::NoClavicle)
    std::ranges::fill(samples[0], model.fixedClavicleRad());
  const SampleTrig t1(samples[0]), t2(samples[1]), t3(samples[2]), t4(samples[3]), t5(samples[4]);
  const std::size_t n1 = samples[0].size(), n2 = samples[1].size(), n3 = samples[2].size(),
                    n4 = samples[3].size(), n5 = samples[4].size();
  const double m = d.mMm, d3 = d.b1Mm + d.b2Mm;

  std::vector<Eigen::Matrix3d> k(n3 * n4);  // rows A, B, C; columns 1, c5, s5
  for (std::size_t i3 = 0; i3 < n3; ++i3)
    for (std::size_t i4 = 0; i4 < n4; ++i4) {
      const double s3 = t3.s[i3], c3 = t3.c[i3], s4 = t4.s[i4], c4 = t4.c[i4];
      k[i3 * n4 + i4] << c3 * d3, m * c3, -m * s3 * c4,  //
          s3 * d3, m * s3, m * c3 * c4,                  //
          0.0, 0.0, m * s4;
    }

  const bool transverse = model.variant() == Variant::TransverseClavicle;
  const double offsetY = d.h2Mm - d.c2Mm;
  const std::size_t outer = n1 * n2 * n3;
  parallelBlocks(outer, workers, [&](std::size_t begin, std::size_t end) {
    for (std::size_t o = begin; o < end; ++o) {
      const std::size_t i3 = o % n3, i12 = o / n3, i2 = i12 % n2, i1 = i12 / n2;
      const double sg1 = t1.s[i1], cg1 = t1.c[i1], s2 = t2.s[i2], c2 = t2.c[i2];
      Eigen::Matrix3d l;
      Eigen::Vector3d offset;
      if (transverse) {
        l << cg1 * s2, -sg1, -cg1 * c2,  //
            sg1 * s2, cg1, -sg1 * c2,    //
            -c2, 0.0, -s2;
        offset << cg1 * d.c1Mm - sg1 * offsetY + d.x1Mm, sg1 * d.c1Mm + cg1 * offsetY + d.y1Mm,
            d.z1Mm;
      } else {
        const double s12 = sg1 * c2 + cg1 * s2, c12 = cg1 * c2 - sg1 * s2;
        l << s12, 0.0, -c12,  //
            0.0, 1.0, 0.0,    //
            -c12, 0.0, -s12;
        offset << d.c1Mm * cg1 + d.x1Mm, offsetY + d.y1Mm, d.c1Mm * sg1 + d.z1Mm;
      }
      for (std::size_t i4 = 0; i4 < n4; ++i4) {
        Eigen::Matrix3d q = l * k[i3 * n4 + i4];
        q.col(0) += offset;
        const double x0 = q(0, 0), xc = q(0, 1), xs = q(0, 2);
        const double y0 = q(1, 0), yc = q(1, 1), ys = q(1, 2);
        const double z0 = q(2, 0), zc = q(2, 1), zs = q(2, 2);
        double* __restrict row = out + 3 * ((o * n4 + i4) * n5);
        const double* __restrict s5 = t5.s.data();
        const double* __restrict c5 = t5.c.data();
        for (std::size_t i5 = 0; i5 < n5; ++i5) {
          row[3 * i5 + 0] = x0 + xc * c5[i5] + xs * s5[i5];
          row[3 * i5 + 1] = y0 + yc * c5[i5] + ys * s5[i5];
          row[3 * i5 + 2] = z0 + zc * c5[i5] + zs * s5[i5];
        }
      }
    }
  });
}

// The 4×4 chain on a grid: each joint's E_i is built once per sample, and every pose
// multiplies the six transforms ([PM18] eqs. 3–4 / 11) without reusing partial products.
void chainGrid(const ExoskeletonModel& model, const JointGrid& grid, double* out, int workers) {
  std::array<std::vector<Eigen::Matrix4d>, kJointCount> e;
  for (int j = 0; j < kJointCount; ++j) {
    for (double angle : grid.samplesRad[static_cast<std::size_t>(j)]) {
      JointAngles q = JointAngles::Zero();
      q[j] = angle;
      e[static_cast<std::size_t>(j)].push_back(eulerTransform(chainRows(model, q)[j]));
    }
  }
  const Eigen::Matrix4d e6 = eulerTransform(chainRows(model, JointAngles::Zero())[5]);
  const Eigen::Vector4d local = trackedPointInLastFrame(model.dimensions()).homogeneous();
  const std::size_t n2 = e[1].size(), n3 = e[2].size(), n4 = e[3].size(), n5 = e[4].size();
  parallelBlocks(grid.poseCount(), workers, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      std::size_t r = p;
      const std::size_t i5 = r % n5;
      r /= n5;
      const std::size_t i4 = r % n4;
      r /= n4;
      const std::size_t i3 = r % n3;
      r /= n3;
      const std::size_t i2 = r % n2, i1 = r / n2;
      const Eigen::Matrix4d mt = e[0][i1] * e[1][i2] * e[2][i3] * e[3][i4] * e[4][i5] * e6;
      const Eigen::Vector4d point = mt * local;
      out[3 * p + 0] = point.x();
      out[3 * p + 1] = point.y();
      out[3 * p + 2] = point.z();
    }
  });
}

}  // namespace

std::size_t JointGrid::poseCount() const {
  std::size_t n = 1;
  for (const auto& s : samplesRad) n *= s.size();
  return n;
}

JointAngles JointGrid::pose(std::size_t index) const {
  assert(index < poseCount());
  JointAngles q;
  for (int j = kJointCount - 1; j >= 0; --j) {
    const auto& s = samplesRad[static_cast<std::size_t>(j)];
    q[j] = s[index % s.size()];
    index /= s.size();
  }
  return q;
}

JointGrid gridOverRanges(const ExoskeletonModel& model,
                         const std::array<int, kJointCount>& samplesPerJoint) {
  JointGrid grid;
  for (int j = 0; j < kJointCount; ++j) {
    auto& s = grid.samplesRad[static_cast<std::size_t>(j)];
    const JointRange& r = model.jointRanges()[static_cast<std::size_t>(j)];
    const int n = std::max(1, samplesPerJoint[static_cast<std::size_t>(j)]);
    if (j == 0 && model.variant() == Variant::NoClavicle) {
      s = {model.fixedClavicleRad()};
    } else if (n == 1) {
      s = {0.5 * (r.minRad + r.maxRad)};
    } else {
      for (int i = 0; i < n; ++i) s.push_back(r.minRad + (r.maxRad - r.minRad) * i / (n - 1));
    }
  }
  return grid;
}

void computeGridFkInto(const ExoskeletonModel& model, const JointGrid& grid, Vertices& out,
                       const BatchFkOptions& options) {
  const std::size_t poses = grid.poseCount();
  if (static_cast<std::size_t>(out.rows()) != poses)
    out.resize(static_cast<Eigen::Index>(poses), 3);
  if (poses == 0) return;
  const int workers = workerCount(options.threads, poses);
  if (options.method == FkMethod::Chain)
    chainGrid(model, grid, out.data(), workers);
  else
    closedFormGrid(model, grid, out.data(), workers);
}

Vertices computeGridFk(const ExoskeletonModel& model, const JointGrid& grid,
                       const BatchFkOptions& options) {
  Vertices out;
  computeGridFkInto(model, grid, out, options);
  return out;
}

Vertices computeBatchFk(const ExoskeletonModel& model, const PoseList& posesRad,
                        const BatchFkOptions& options) {
  const auto poses = static_cast<std::size_t>(posesRad.rows());
  Vertices out(posesRad.rows(), 3);
  const int workers = workerCount(options.threads, poses);
  parallelBlocks(poses, workers, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const JointAngles q = posesRad.row(row).transpose();
      out.row(row) = (options.method == FkMethod::Chain ? trackedPointByChain(model, q)
                                                        : trackedPoint(model, q))
                         .transpose();
    }
  });
  return out;
}

}  // namespace exofit::kinematics
