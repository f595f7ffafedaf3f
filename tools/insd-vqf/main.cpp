// insd-vqf DATASET_DIR OUT.csv: the official VQF (9D, its default parameters) over the data set's
// imu0/ and mag0/, written as "#timestamp [ns],q_RS_w,q_RS_x,q_RS_y,q_RS_z" (body -> NED, true
// north), one row per IMU sample: the same input the service's replay gives the ekf, scored by
// insd-accuracy's seed table with the same code as the ekf's recording.
//
// VQF's earth frame is z up with its y axis along the horizontal field (magnetic north): ENU of
// magnetic north. So q_NED<-body = Rz(declination) * R_NED<-ENU * q_ENU<-body. The body frame is
// whatever the IMU's is (the truth's too): VQF only needs it right-handed.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <Eigen/Geometry>
#include <vqf.hpp>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/navmath/angles.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: insd-vqf DATASET_DIR OUT.csv\n";
    return 2;
  }
  try {
    const std::filesystem::path folder = argv[1];
    const insd::asl::DatasetInfo info = insd::asl::read_dataset_info(folder);
    const std::vector<insd::ImuSample> imu = insd::asl::read_imu(folder);
    const std::vector<insd::MagSample> mag = insd::asl::read_mag(folder);
    if (imu.size() < 2) {
      std::cerr << "insd-vqf: " << folder << " has fewer than 2 IMU samples\n";
      return 1;
    }
    const double dt_s = static_cast<double>(imu.back().t_ns - imu.front().t_ns) * 1e-9 /
                        static_cast<double>(imu.size() - 1);
    VQF vqf(dt_s);
    // NED <- ENU (axes swapped, z flipped), then magnetic north -> true north about down.
    Eigen::Matrix3d ned_from_enu;
    ned_from_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    const double decl_rad = insd::navmath::deg_to_rad(info.magnetic_declination_deg);
    const Eigen::Quaterniond q_true_enu(Eigen::AngleAxisd(decl_rad, Eigen::Vector3d::UnitZ()) * ned_from_enu);

    std::ofstream out(argv[2]);
    out << "#timestamp [ns],q_RS_w,q_RS_x,q_RS_y,q_RS_z\n";
    out.precision(12);
    std::size_t m = 0;
    for (const insd::ImuSample& s : imu) {
      // The latest magnetometer sample at or before this IMU instant (none yet: 6D update).
      while (m + 1 < mag.size() && mag[m + 1].t_ns <= s.t_ns) ++m;
      double gyr[3] = {s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2]};
      double acc[3] = {s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]};
      if (!mag.empty() && mag[m].t_ns <= s.t_ns) {
        double mg[3] = {mag[m].mag_uT[0], mag[m].mag_uT[1], mag[m].mag_uT[2]};
        vqf.update(gyr, acc, mg);
      } else {
        vqf.update(gyr, acc);
      }
      double q[4];
      vqf.getQuat9D(q);
      const Eigen::Quaterniond q_nb = (q_true_enu * Eigen::Quaterniond(q[0], q[1], q[2], q[3])).normalized();
      out << s.t_ns << ',' << q_nb.w() << ',' << q_nb.x() << ',' << q_nb.y() << ',' << q_nb.z() << '\n';
    }
    if (!out) {
      std::cerr << "insd-vqf: cannot write " << argv[2] << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "insd-vqf: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
