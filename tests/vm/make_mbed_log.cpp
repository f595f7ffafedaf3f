// Writes the candump log the in-VM service case plays onto vcan0 with canplayer: the mbed at rest,
// tilted, streaming the insd_mbed protocol (IMU_TIME, IMU_GYRO, IMU_ACCEL, IMU_MAG every sample,
// MBED_STATUS once a second), in `candump -l` format. The attitude it encodes is printed so the
// checking side reads it from the same place: "attitude_deg ROLL PITCH YAW".
// Usage: make_mbed_log OUT.log [seconds=8] [rate_hz=200]
#include <Eigen/Geometry>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "can/insd_mbed_protocol.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity_m_s2 = 9.80665;
constexpr double kRoll_deg = 10.0, kPitch_deg = -5.0, kYaw_deg = 30.0;

void put_frame(std::FILE* f, double t_s, std::uint32_t id, const std::uint8_t* d) {
  std::fprintf(f, "(%.6f) can0 %03X#", 1700000000.0 + t_s, id);
  for (int i = 0; i < insd_mbed::kFrameDlc; ++i) std::fprintf(f, "%02X", d[i]);
  std::fputc('\n', f);
}

insd_mbed::Vector3 vec(std::uint16_t counter, const Eigen::Vector3d& v) {
  insd_mbed::Vector3 out;
  out.counter = counter;
  out.x = static_cast<float>(v.x());
  out.y = static_cast<float>(v.y());
  out.z = static_cast<float>(v.z());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.log [seconds] [rate_hz]\n", argv[0]);
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 8.0;
  const double rate_hz = argc > 3 ? std::atof(argv[3]) : 200.0;
  if (!(seconds > 0.0) || !(rate_hz > 0.0)) {
    std::fprintf(stderr, "seconds and rate_hz must be positive\n");
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "w");
  if (f == nullptr) {
    std::fprintf(stderr, "%s: %s\n", argv[1], std::strerror(errno));
    return 1;
  }
  const double d2r = kPi / 180.0;
  // q_nb (body FRD -> NED), ZYX Euler angles.
  const Eigen::Quaterniond q_nb = Eigen::AngleAxisd(kYaw_deg * d2r, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(kPitch_deg * d2r, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(kRoll_deg * d2r, Eigen::Vector3d::UnitX());
  // At rest the accelerometer reads the reaction to gravity, -g along NED down, in body axes.
  const Eigen::Vector3d f_b_m_s2 = q_nb.conjugate() * Eigen::Vector3d(0.0, 0.0, -kGravity_m_s2);
  const Eigen::Vector3d m_b_uT = q_nb.conjugate() * Eigen::Vector3d(27.5, -1.0, 10.6);  // Quito, NED
  const Eigen::Vector3d w_b_rad_s = Eigen::Vector3d::Zero();

  const long n = static_cast<long>(seconds * rate_hz);
  std::uint8_t d[8];
  for (long i = 0; i < n; ++i) {
    const double t_s = static_cast<double>(i) / rate_hz;
    const auto counter = static_cast<std::uint16_t>(i & 0xffff);
    if (i % static_cast<long>(rate_hz) == 0) {
      insd_mbed::MbedStatus s;
      s.uptime_ms = static_cast<std::uint32_t>(t_s * 1000.0);
      s.state = insd_mbed::kStateRunning;
      insd_mbed::encode_status(s, d);
      put_frame(f, t_s, insd_mbed::kIdMbedStatus, d);
    }
    insd_mbed::SampleTime st;
    st.counter = counter;
    st.time_us = static_cast<std::uint32_t>(t_s * 1e6);
    st.mag_in_sample = true;
    insd_mbed::encode_sample_time(st, d);
    put_frame(f, t_s, insd_mbed::kIdImuTime, d);
    insd_mbed::encode_vector(insd_mbed::kIdImuGyro, vec(counter, w_b_rad_s), d);
    put_frame(f, t_s + 50e-6, insd_mbed::kIdImuGyro, d);
    insd_mbed::encode_vector(insd_mbed::kIdImuAccel, vec(counter, f_b_m_s2), d);
    put_frame(f, t_s + 100e-6, insd_mbed::kIdImuAccel, d);
    insd_mbed::encode_vector(insd_mbed::kIdImuMag, vec(counter, m_b_uT), d);
    put_frame(f, t_s + 150e-6, insd_mbed::kIdImuMag, d);
  }
  std::fclose(f);
  std::printf("attitude_deg %.1f %.1f %.1f\n", kRoll_deg, kPitch_deg, kYaw_deg);
  return 0;
}
