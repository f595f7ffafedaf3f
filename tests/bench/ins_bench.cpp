// Cost of the INS's prediction step (the error-state filter's covariance propagation at the IMU
// rate, its largest cost), at the filter's own state count and, for the ratio in one run, of the
// same dense propagation at other sizes (what an added error state costs):
//   build/release/bin/bench_ins
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "insd/ins/error_state_filter.hpp"
#include "insd/navmath/rotation.hpp"

namespace {

// One 200 Hz prediction of the filter as built (kStates states), at a tilted, moving state.
void BM_InsPredict(benchmark::State& state) {
  insd::ins::ErrorStateFilter kf;
  kf.x.nav.q_nb = insd::navmath::quat_from_euler(0.1, -0.2, 2.3);
  kf.x.nav.v_ned_m_s = {5.0, -3.0, 0.5};
  kf.x.nav.lat_rad = 0.8;
  kf.x.nav.alt_m = 400.0;
  kf.p = insd::ins::StateMat::Identity() * 1e-2;
  insd::ins::ProcessNoise q;
  q.gyro_rad_s_sqrt_hz = 1.7e-4;
  q.accel_m_s2_sqrt_hz = 3e-3;
  const Eigen::Vector3d gyro(0.01, -0.02, 0.3), accel(0.5, -0.3, -9.8);
  for (auto _ : state) {
    kf.predict(gyro, accel, 0.005, q);
    benchmark::DoNotOptimize(kf.p(0, 0));
  }
  state.counters["states"] = insd::ins::kStates;
}
BENCHMARK(BM_InsPredict);

// One three-row update (a GNSS position's), accepted: gain, covariance (expanded Joseph form),
// injection. The state is restored each time so every iteration does the same work.
void BM_InsUpdate3(benchmark::State& state) {
  insd::ins::ErrorStateFilter kf;
  kf.p = insd::ins::StateMat::Identity() * 1e-2;
  Eigen::Matrix<double, 3, insd::ins::kStates> h = Eigen::Matrix<double, 3, insd::ins::kStates>::Zero();
  h.block<3, 3>(0, insd::ins::kPos) = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 0.25;
  const insd::ins::ErrorStateFilter start = kf;
  for (auto _ : state) {
    kf = start;
    benchmark::DoNotOptimize(kf.update<3>(Eigen::Vector3d(0.1, -0.2, 0.3), h, r, 1e6).accepted);
  }
}
BENCHMARK(BM_InsUpdate3);

// The dense propagation phi P phi^T + symmetrisation alone, at N states.
template <int N>
void BM_DensePropagation(benchmark::State& state) {
  using Mat = Eigen::Matrix<double, N, N>;
  Mat p = Mat::Identity() * 1e-2;
  Mat f = Mat::Random() * 1e-3;
  const Mat phi = Mat::Identity() + f + 0.5 * f * f;
  for (auto _ : state) {
    p = phi * p * phi.transpose();
    p = 0.5 * (p + p.transpose()).eval();
    benchmark::DoNotOptimize(p(0, 0));
  }
  state.counters["states"] = N;
}
BENCHMARK(BM_DensePropagation<22>);
BENCHMARK(BM_DensePropagation<25>);
BENCHMARK(BM_DensePropagation<26>);
BENCHMARK(BM_DensePropagation<28>);
BENCHMARK(BM_DensePropagation<29>);
BENCHMARK(BM_DensePropagation<31>);

}  // namespace

BENCHMARK_MAIN();
