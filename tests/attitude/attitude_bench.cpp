// Cost of one IMU-sample update (gyro propagation + accelerometer update) and one magnetometer
// update of each attitude core. Run: build/bin/bench_attitude
#include <benchmark/benchmark.h>

#include "insd/attitude/complementary_filter.hpp"
#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"

namespace {

template <class F>
void BM_ImuUpdate(benchmark::State& state) {
  F f;
  const Eigen::Vector3d gyro(0.01, -0.02, 0.03), accel(0.1, -0.2, -9.8), mag(20.0, 1.0, 45.0);
  f.update_imu(gyro, accel, 0.0035);
  f.update_mag(mag, 0.0035);
  double k = 0.0;
  for (auto _ : state) {
    k += 1e-4;
    f.update_imu(gyro, accel + Eigen::Vector3d(k, 0.0, 0.0), 0.0035);
    benchmark::DoNotOptimize(f.q_nb());
    if (k > 0.5) k = 0.0;
  }
}

template <class F>
void BM_ImuAndMagUpdate(benchmark::State& state) {
  F f;
  const Eigen::Vector3d gyro(0.01, -0.02, 0.03), accel(0.1, -0.2, -9.8), mag(20.0, 1.0, 45.0);
  f.update_imu(gyro, accel, 0.0035);
  f.update_mag(mag, 0.0035);
  for (auto _ : state) {
    f.update_imu(gyro, accel, 0.0035);
    f.update_mag(mag, 0.0035);
    benchmark::DoNotOptimize(f.q_nb());
  }
}

BENCHMARK(BM_ImuUpdate<insd::attitude::ComplementaryFilter>)->Name("complementary/imu");
BENCHMARK(BM_ImuUpdate<insd::attitude::Mekf>)->Name("ekf_quaternion/imu");
BENCHMARK(BM_ImuUpdate<insd::attitude::EulerEkf>)->Name("ekf_euler/imu");
BENCHMARK(BM_ImuAndMagUpdate<insd::attitude::ComplementaryFilter>)->Name("complementary/imu+mag");
BENCHMARK(BM_ImuAndMagUpdate<insd::attitude::Mekf>)->Name("ekf_quaternion/imu+mag");
BENCHMARK(BM_ImuAndMagUpdate<insd::attitude::EulerEkf>)->Name("ekf_euler/imu+mag");

}  // namespace

BENCHMARK_MAIN();
