// Cost of one IMU-sample update (gyro propagation + accelerometer update) and one magnetometer
// update of each attitude core. Run: build/release/bin/bench_attitude
//   */imu, */imu+mag: one constant sample (a body at rest) again and again;
//   */9d_motion: one sample per iteration of the closed 9D script of attitude_bench_input.hpp
//   (turns about every axis), the input the official VQF replays too when the bench is built with
//   -DINSD_VQF_DIR=<checkout> (attitude_bench_vqf.cpp), so the ratio is measured in one run.
#include <benchmark/benchmark.h>

#include "attitude_bench_input.hpp"
#include "insd/attitude/complementary_filter.hpp"
#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"

namespace {

using insd::attitude::testing::kBenchAccel_m_s2;
using insd::attitude::testing::kBenchDt_s;
using insd::attitude::testing::kBenchGyro_rad_s;
using insd::attitude::testing::kBenchMag_uT;

template <class F>
void BM_ImuUpdate(benchmark::State& state) {
  F f;
  f.update_imu(kBenchGyro_rad_s, kBenchAccel_m_s2, kBenchDt_s);
  f.update_mag(kBenchMag_uT, kBenchDt_s);
  double k = 0.0;
  for (auto _ : state) {
    k += 1e-4;
    f.update_imu(kBenchGyro_rad_s, kBenchAccel_m_s2 + Eigen::Vector3d(k, 0.0, 0.0), kBenchDt_s);
    benchmark::DoNotOptimize(f.q_nb());
    if (k > 0.5) k = 0.0;
  }
}

template <class F>
void BM_ImuAndMagUpdate(benchmark::State& state) {
  F f;
  f.update_imu(kBenchGyro_rad_s, kBenchAccel_m_s2, kBenchDt_s);
  f.update_mag(kBenchMag_uT, kBenchDt_s);
  for (auto _ : state) {
    f.update_imu(kBenchGyro_rad_s, kBenchAccel_m_s2, kBenchDt_s);
    f.update_mag(kBenchMag_uT, kBenchDt_s);
    benchmark::DoNotOptimize(f.q_nb());
  }
}

template <class F>
void BM_Motion9d(benchmark::State& state) {
  static const auto in = insd::attitude::testing::bench_motion_9d();
  F f;
  const auto sample = [&](std::size_t i) {
    f.update_imu(in.gyro_rad_s[i], in.accel_m_s2[i], in.dt_s);
    f.update_mag(in.mag_uT[i], in.dt_s);
  };
  for (std::size_t i = 0; i < in.size(); ++i) sample(i);  // past alignment and initial transients
  std::size_t i = 0;
  for (auto _ : state) {
    sample(i);
    benchmark::DoNotOptimize(f.q_nb());
    if (++i == in.size()) i = 0;
  }
}

BENCHMARK(BM_ImuUpdate<insd::attitude::ComplementaryFilter>)->Name("complementary/imu");
BENCHMARK(BM_ImuUpdate<insd::attitude::Mekf>)->Name("ekf_quaternion/imu");
BENCHMARK(BM_ImuUpdate<insd::attitude::EulerEkf>)->Name("ekf_euler/imu");
BENCHMARK(BM_ImuAndMagUpdate<insd::attitude::ComplementaryFilter>)->Name("complementary/imu+mag");
BENCHMARK(BM_ImuAndMagUpdate<insd::attitude::Mekf>)->Name("ekf_quaternion/imu+mag");
BENCHMARK(BM_ImuAndMagUpdate<insd::attitude::EulerEkf>)->Name("ekf_euler/imu+mag");
BENCHMARK(BM_Motion9d<insd::attitude::ComplementaryFilter>)->Name("complementary/9d_motion");
BENCHMARK(BM_Motion9d<insd::attitude::Mekf>)->Name("ekf_quaternion/9d_motion");
BENCHMARK(BM_Motion9d<insd::attitude::EulerEkf>)->Name("ekf_euler/9d_motion");

}  // namespace

BENCHMARK_MAIN();
