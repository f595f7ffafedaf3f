// A small generator of IMU/magnetometer samples for the attitude tests: a body following a
// scripted attitude (hold, or turn at a constant rate about a body axis), with white noise and
// constant biases. Deterministic (fixed random seed), so thresholds in the tests are reproducible.
//
// Conventions as in records.hpp: q_nb body -> NED, specific force f_b = R_nb^T (0, 0, -g) at rest,
// field m_b = R_nb^T m_ned.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/rotation.hpp"
#include "insd/records.hpp"

namespace insd::attitude::testing {

struct SensorModel {
  double rate_hz = 100.0;
  double gyro_noise_rad_s = 0.0;   // 1-sigma per sample
  double accel_noise_m_s2 = 0.0;
  double mag_noise_uT = 0.0;
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale_error = Eigen::Vector3d::Zero();  // per axis: 0.02 reads 2 % high
  Eigen::Vector3d field_ned_uT{20.0, 0.0, 45.0};  // horizontal to magnetic north, dip ~66 deg
  double gravity_m_s2 = 9.81;
  std::uint32_t random_seed = 7;
};

// The seed paper's chips (datasheet figures): ITG-3200 gyro (0.38 deg/s rms total noise at a 100 Hz
// bandwidth), ADXL345 accelerometer (~1 LSB of 3.9 mg rms at 100 Hz), LSM303DLM magnetometer
// (a few LSB of ~0.09 uT at +-1.3 gauss); the residual biases are what a calibration leaves.
inline SensorModel seed_chips() {
  SensorModel m;
  m.rate_hz = 100.0;  // the seed's h = dt = 0.01
  m.gyro_noise_rad_s = 0.38 * 3.14159265358979 / 180.0;
  m.accel_noise_m_s2 = 3.9e-3 * 9.81;
  m.mag_noise_uT = 0.3;
  m.gyro_bias_rad_s = Eigen::Vector3d(0.03, -0.05, 0.02) * 3.14159265358979 / 180.0;
  m.accel_bias_m_s2 = Eigen::Vector3d(7e-3, -7e-3, 5e-3) * 9.81;  // 9.9 mg horizontal
  return m;
}

class SyntheticImu {
 public:
  SyntheticImu(const SensorModel& model, const Eigen::Quaterniond& q0_nb)
      : m_(model), q_nb_(q0_nb.normalized()), rng_(model.random_seed) {}

  // Next sample pair while the body turns at body rate omega_b (zero to hold still).
  void step(const Eigen::Vector3d& omega_b_rad_s, ImuSample& imu, MagSample& mag) {
    const double dt = 1.0 / m_.rate_hz;
    q_nb_ = (q_nb_ * navmath::quat_exp(omega_b_rad_s * dt)).normalized();
    t_ns_ += static_cast<std::int64_t>(1e9 * dt);
    const Eigen::Matrix3d r_bn = q_nb_.toRotationMatrix().transpose();
    const Eigen::Vector3d f_b = r_bn * Eigen::Vector3d(0.0, 0.0, -m_.gravity_m_s2);
    const Eigen::Vector3d gyro = omega_b_rad_s + m_.gyro_scale_error.cwiseProduct(omega_b_rad_s) +
                                 m_.gyro_bias_rad_s + noise(m_.gyro_noise_rad_s);
    const Eigen::Vector3d accel = f_b + m_.accel_bias_m_s2 + noise(m_.accel_noise_m_s2);
    const Eigen::Vector3d field = r_bn * (m_.field_ned_uT + disturbance_ned_uT) + disturbance_body_uT +
                                  noise(m_.mag_noise_uT);
    imu = ImuSample{};
    imu.t_ns = t_ns_;
    imu.gyro_rad_s = navmath::to_array(gyro);
    imu.accel_m_s2 = navmath::to_array(accel);
    mag = MagSample{};
    mag.t_ns = t_ns_;
    mag.mag_uT = navmath::to_array(field);
  }

  const Eigen::Quaterniond& q_nb() const { return q_nb_; }
  double dt_s() const { return 1.0 / m_.rate_hz; }

  // Magnetic disturbances added to the Earth's field: a magnet fixed in the room (constant in NED,
  // so it turns with the attitude in the body) and one fixed to the sensor (constant in the body,
  // a hard-iron error the calibration missed). Zero: none.
  Eigen::Vector3d disturbance_ned_uT = Eigen::Vector3d::Zero();
  Eigen::Vector3d disturbance_body_uT = Eigen::Vector3d::Zero();

 private:
  Eigen::Vector3d noise(double sigma) {
    if (sigma <= 0.0) return Eigen::Vector3d::Zero();
    return {sigma * normal_(rng_), sigma * normal_(rng_), sigma * normal_(rng_)};
  }
  SensorModel m_;
  Eigen::Quaterniond q_nb_;
  std::int64_t t_ns_ = 0;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Runs a core (update_imu / update_mag in seconds) over `seconds` of the generator turning at
// `omega` (body rad/s): every sample fed at the generator's nominal step.
template <class Core>
void run_core(Core& f, SyntheticImu& sim, const Eigen::Vector3d& omega, double seconds) {
  insd::ImuSample imu;
  insd::MagSample mag;
  const int n = static_cast<int>(std::lround(seconds / sim.dt_s()));
  for (int k = 0; k < n; ++k) {
    sim.step(omega, imu, mag);
    f.update_imu(navmath::to_eigen(imu.gyro_rad_s), navmath::to_eigen(imu.accel_m_s2), sim.dt_s());
    f.update_mag(navmath::to_eigen(mag.mag_uT), sim.dt_s());
  }
}

}  // namespace insd::attitude::testing
