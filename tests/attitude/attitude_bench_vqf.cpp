// The official VQF (Laidig & Seel, C++ implementation, not part of insd) on the same input as the
// insd cores in attitude_bench.cpp: built into bench_attitude only when the cache variable
// INSD_VQF_DIR names a checkout of it (tests/attitude/CMakeLists.txt).
#include <benchmark/benchmark.h>

#include <vqf.hpp>

#include "attitude_bench_input.hpp"

namespace {

using insd::attitude::testing::kBenchAccel_m_s2;
using insd::attitude::testing::kBenchDt_s;
using insd::attitude::testing::kBenchGyro_rad_s;
using insd::attitude::testing::kBenchMag_uT;

void BM_VqfImuAndMag(benchmark::State& state) {
  VQF f(kBenchDt_s);
  f.update(kBenchGyro_rad_s.data(), kBenchAccel_m_s2.data(), kBenchMag_uT.data());
  double q[4];
  for (auto _ : state) {
    f.update(kBenchGyro_rad_s.data(), kBenchAccel_m_s2.data(), kBenchMag_uT.data());
    f.getQuat9D(q);
    benchmark::DoNotOptimize(q);
  }
}

void BM_VqfMotion9d(benchmark::State& state) {
  static const auto in = insd::attitude::testing::bench_motion_9d();
  VQF f(in.dt_s);
  for (std::size_t i = 0; i < in.size(); ++i)
    f.update(in.gyro_rad_s[i].data(), in.accel_m_s2[i].data(), in.mag_uT[i].data());
  double q[4];
  std::size_t i = 0;
  for (auto _ : state) {
    f.update(in.gyro_rad_s[i].data(), in.accel_m_s2[i].data(), in.mag_uT[i].data());
    f.getQuat9D(q);
    benchmark::DoNotOptimize(q);
    if (++i == in.size()) i = 0;
  }
}

BENCHMARK(BM_VqfImuAndMag)->Name("vqf/imu+mag");
BENCHMARK(BM_VqfMotion9d)->Name("vqf/9d_motion");

}  // namespace
