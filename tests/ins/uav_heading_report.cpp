// Prints, for a simulated multirotor flight file (plugins/sim/flights/uav_*.toml or one of your
// own), how the INS's heading does over time against what it claims, and the states the heading
// leans on against the simulator's truth (issue 17, item 4):
//   build/release/bin/uav_heading_report plugins/sim/flights/uav_survey.toml [ins options TOML [window s]]
// Every window (5 s): heading error and its 1-sigma, the learnt motor field (uT per unit thrust ratio,
// body FRD) beside the flight's motor_field_uT, the learnt gyro z bias beside the one the gyro
// shows over the window (its reading less the truth's rotation), the thrust ratio, the mean mag update's
// test ratio (innovation against its gate). At the end: RMSEs, the heading error in sigmas, and the whiteness of
// the heading innovation (its autocorrelation at lags of 0.1, 1 and 5 s). Not a test: diagnosis.
#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "insd/ins/error_state.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "uav_flight_runner.hpp"

using namespace insd;
using namespace insd::ins;
using namespace insd::ins::testing;

namespace {

constexpr double kGravity_m_s2 = 9.8068;  // the flights' site (tests compare, not navigate)
constexpr double kThrustTau_s = 0.1;      // the INS's thrust low-pass


Eigen::Vector3d vec3_of(const toml::node_view<const toml::node>& v) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (const toml::array* a = v.as_array()) {
    for (std::size_t i = 0; i < 3 && i < a->size(); ++i) out(static_cast<int>(i)) = (*a)[i].value_or(0.0);
  }
  return out;
}

double autocorr(const std::vector<double>& x, std::size_t lag) {
  if (x.size() <= lag + 2) return std::nan("");
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double c0 = 0.0, cl = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) c0 += (x[i] - mean) * (x[i] - mean);
  for (std::size_t i = lag; i < x.size(); ++i) cl += (x[i] - mean) * (x[i - lag] - mean);
  return c0 > 0.0 ? cl / c0 : std::nan("");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FLIGHT.toml [ins-options-toml]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  const std::string ins_options = argc > 2 ? argv[2] : "";
  const double window_s = argc > 3 ? std::atof(argv[3]) : 5.0;
  const toml::table file = toml::parse_file(path);
  const Eigen::Vector3d c_true_uT = vec3_of(file["source"][0]["motor_field_uT"]);
  const UavFlight flight = fly_uav_file(path);

  SiteInfo site = flight.site;
  site.vehicle = VehicleKind::kMultirotor;
  InsParams p{};
  const Status st = load_ins_params(toml::parse(ins_options), site, p);
  if (!st.is_ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  InsEstimator ins;
  ins.configure(p, site);

  const Eigen::Vector3d w_ie_n = navmath::wgs84::earth_rate_ned(navmath::deg_to_rad(site.origin_lat_deg));
  // Window accumulators: the gyro's integrated z reading and the truth's z rotation.
  double gyro_z_int = 0.0, truth_z_int = 0.0, win_t_s = 0.0, nis_sum = 0.0;
  int nis_n = 0;
  bool have_truth = false;
  Eigen::Quaterniond q_prev = Eigen::Quaterniond::Identity();
  std::int64_t t_prev_imu_ns = 0, t_prev_truth_ns = 0, t_window_ns = 0;
  double sq_att = 0.0, sq_yaw = 0.0, sq_z = 0.0;
  double sq_tilt[2] = {0.0, 0.0}, sq_tilt_z[2] = {0.0, 0.0};  // about north, about east
  int n_scored = 0;
  std::vector<double> heading_innov_rad, truth_resid_rad;
  Eigen::Vector3d v_prev = Eigen::Vector3d::Constant(std::nan(""));
  double r_imu = 0.0, r_true = 0.0, sq_dr = 0.0, sum_dr = 0.0;
  int n_dr = 0;
  double fit_rr = 0.0;
  bool truth_moving = false;
  Eigen::Vector3d fit_rm = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, double>> resid_samples;
  double last_imu_gz = 0.0;

  std::printf("#   t_s  yaw_err  yaw_sd   c_est_x  c_est_y  c_est_z   c_true(x,y,z)    bgz_est  bgz_gyro   thrust  gate_ratio rest\n");
  for (const SensorRecord& r : flight.records) {
    switch (r.kind) {
      case RecordKind::kImu: {
        if (t_prev_imu_ns != 0) {
          const double dt_s = static_cast<double>(r.imu.t_ns - t_prev_imu_ns) * 1e-9;
          gyro_z_int += last_imu_gz * dt_s;
        }
        last_imu_gz = r.imu.gyro_rad_s[2];
        if (t_prev_imu_ns != 0) {
          const double dt_s = static_cast<double>(r.imu.t_ns - t_prev_imu_ns) * 1e-9;
          r_imu += (-r.imu.accel_m_s2[2] / kGravity_m_s2 - r_imu) * dt_s / (kThrustTau_s + dt_s);
        }
        t_prev_imu_ns = r.imu.t_ns;
        ins.on_imu(r.imu);
        break;
      }
      case RecordKind::kMag: {
        const InsFilter& core = ins.core();
        const MotorFieldCompensation& mf = core.motor_field();
        if (core.state().aligned && mf.reference_known()) {
          const FullState& x = ins.filter().x;
          const Eigen::Vector3d m_b = navmath::to_eigen(r.mag.mag_uT);
          const Eigen::Vector3d ref_ned = mf.reference_ned_uT();
          const Eigen::Vector3d m_n = x.nav.q_nb * (m_b - x.motor_field_uT * mf.thrust_ratio());
          const double innov_rad = navmath::wrap_pi(std::atan2(ref_ned.y(), ref_ned.x()) - std::atan2(m_n.y(), m_n.x()));
          heading_innov_rad.push_back(innov_rad);
          // The model's residual with the true attitude and motor field: what the mag update sees
          // when every state is right (white if the model is the simulator's).
          const Eigen::Vector3d m_true_n = q_prev * (m_b - c_true_uT * mf.thrust_ratio());
          if (!ins.at_rest()) {
            const Eigen::Vector3d resid_b = m_b - q_prev.conjugate() * navmath::to_eigen(flight.site.field_ned_uT);
            fit_rr += r_imu * r_imu;
            fit_rm += resid_b * r_imu;
            // Moving only: on the ground with the motors stopped (after a landing, until the rest
            // test holds) the proxy reads the ground's reaction as hover thrust.
            if (truth_moving) resid_samples.push_back({resid_b, r_imu});
            sq_dr += (mf.thrust_ratio() - r_true) * (mf.thrust_ratio() - r_true);
            sum_dr += mf.thrust_ratio() - r_true;
            ++n_dr;
          }
          truth_resid_rad.push_back(
              navmath::wrap_pi(std::atan2(ref_ned.y(), ref_ned.x()) - std::atan2(m_true_n.y(), m_true_n.x())));
        }
        ins.on_mag(r.mag);
        const float ratio = ins.core().state().mag_ratio;
        if (std::isfinite(ratio)) {
          nis_sum += static_cast<double>(ratio);
          ++nis_n;
        }
        break;
      }
      case RecordKind::kGnss: ins.on_gnss(r.gnss); break;
      case RecordKind::kTruth: {
        const Eigen::Quaterniond q_true = navmath::to_eigen(r.truth.q_nb);
        if (have_truth) {
          const Eigen::Vector3d dtheta_b = navmath::quat_log(q_prev.conjugate() * q_true);
          const double dt_s = static_cast<double>(r.truth.t_ns - t_prev_truth_ns) * 1e-9;
          const Eigen::Vector3d w_ie_b = q_true.conjugate() * w_ie_n;
          truth_z_int += dtheta_b.z() + w_ie_b.z() * dt_s;
          win_t_s += dt_s;
        }
        if (have_truth) {
          const double dt_s = static_cast<double>(r.truth.t_ns - t_prev_truth_ns) * 1e-9;
          const Eigen::Vector3d v_true = navmath::to_eigen(r.truth.v_ned_m_s);
          if (dt_s > 0.0 && v_prev.allFinite() && v_true.allFinite()) {
            // Specific force from the truth's acceleration (gravity down, NED): its body -z over g.
            const Eigen::Vector3d f_n = (v_true - v_prev) / dt_s - Eigen::Vector3d(0.0, 0.0, kGravity_m_s2);
            const double r_now = -(q_true.conjugate() * f_n).z() / kGravity_m_s2;
            r_true += (r_now - r_true) * dt_s / (kThrustTau_s + dt_s);
          }
        }
        v_prev = navmath::to_eigen(r.truth.v_ned_m_s);
        truth_moving = (r.truth.flags & kTruthMoving) != 0;
        have_truth = true;
        q_prev = q_true;
        t_prev_truth_ns = r.truth.t_ns;
        if (!ins.core().state().heading_known) break;
        const FullState& x = ins.filter().x;
        const Eigen::Vector3d e_n = navmath::quat_log(q_true * x.nav.q_nb.conjugate());
        const double yaw_err_rad = e_n.z();
        const double yaw_sd_rad = std::sqrt(ins.filter().p(kAtt + 2, kAtt + 2));
        sq_att += e_n.squaredNorm();
        sq_yaw += yaw_err_rad * yaw_err_rad;
        sq_z += yaw_err_rad * yaw_err_rad / (yaw_sd_rad * yaw_sd_rad);
        for (int i = 0; i < 2; ++i) {
          sq_tilt[i] += e_n(i) * e_n(i);
          sq_tilt_z[i] += e_n(i) * e_n(i) / ins.filter().p(kAtt + i, kAtt + i);
        }
        ++n_scored;
        if (t_window_ns == 0) t_window_ns = r.truth.t_ns;
        if (static_cast<double>(r.truth.t_ns - t_window_ns) * 1e-9 >= window_s) {
          const double bgz_gyro = win_t_s > 0.0 ? (gyro_z_int - truth_z_int) / win_t_s : std::nan("");
          std::printf("%7.1f %8.3f %7.3f  %8.3f %8.3f %8.3f  (%5.1f,%5.1f,%5.1f) %9.4f %9.4f %8.3f %6.2f %d\n",
                      static_cast<double>(r.truth.t_ns) * 1e-9, navmath::rad_to_deg(yaw_err_rad),
                      navmath::rad_to_deg(yaw_sd_rad), x.motor_field_uT.x(), x.motor_field_uT.y(),
                      x.motor_field_uT.z(), c_true_uT.x(), c_true_uT.y(), c_true_uT.z(),
                      navmath::rad_to_deg(x.gyro_bias_rad_s.z()), navmath::rad_to_deg(bgz_gyro),
                      ins.core().motor_field().thrust_ratio(), nis_n > 0 ? nis_sum / nis_n : std::nan(""),
                      ins.at_rest() ? 1 : 0);
          t_window_ns = r.truth.t_ns;
          gyro_z_int = truth_z_int = win_t_s = nis_sum = 0.0;
          nis_n = 0;
        }
        break;
      }
      default: break;
    }
  }
  const double n = n_scored > 0 ? n_scored : 1.0;
  std::printf("# attitude RMSE %.3f deg, heading RMSE %.3f deg, heading error / sigma RMS %.2f\n",
              navmath::rad_to_deg(std::sqrt(sq_att / n)), navmath::rad_to_deg(std::sqrt(sq_yaw / n)),
              std::sqrt(sq_z / n));
  std::printf("# tilt about north RMSE %.3f deg (%.2f sigma), about east %.3f deg (%.2f sigma)\n",
              navmath::rad_to_deg(std::sqrt(sq_tilt[0] / n)), std::sqrt(sq_tilt_z[0] / n),
              navmath::rad_to_deg(std::sqrt(sq_tilt[1] / n)), std::sqrt(sq_tilt_z[1] / n));
  std::printf("# heading innovation (100 Hz) autocorrelation: lag 0.1 s %.2f, 1 s %.2f, 5 s %.2f\n",
              autocorr(heading_innov_rad, 10), autocorr(heading_innov_rad, 100), autocorr(heading_innov_rad, 500));
  double mean = 0.0, sq = 0.0;
  for (double v : truth_resid_rad) {
    mean += v;
    sq += v * v;
  }
  const double nr = truth_resid_rad.empty() ? 1.0 : static_cast<double>(truth_resid_rad.size());
  std::printf("# heading residual with the true states: mean %.3f deg, rms %.3f deg, autocorrelation 0.1 s %.2f, 1 s %.2f, 5 s %.2f\n",
              navmath::rad_to_deg(mean / nr), navmath::rad_to_deg(std::sqrt(sq / nr)), autocorr(truth_resid_rad, 10),
              autocorr(truth_resid_rad, 100), autocorr(truth_resid_rad, 500));
  const Eigen::Vector3d c_fit = fit_rm / std::max(fit_rr, 1e-9);
  Eigen::Vector3d sq_fit = Eigen::Vector3d::Zero(), sq_true = Eigen::Vector3d::Zero();
  for (const auto& [res, rr] : resid_samples) {
    sq_fit += (res - c_fit * rr).cwiseAbs2();
    sq_true += (res - c_true_uT * rr).cwiseAbs2();
  }
  const double ns = std::max<double>(1.0, static_cast<double>(resid_samples.size()));
  std::printf("# moving, field residual regressed on the accelerometer's thrust ratio: c_fit (%.3f %.3f %.3f), rms after c_fit (%.3f %.3f %.3f) uT, after c_true (%.3f %.3f %.3f) uT\n",
              c_fit.x(), c_fit.y(), c_fit.z(), std::sqrt(sq_fit.x() / ns), std::sqrt(sq_fit.y() / ns), std::sqrt(sq_fit.z() / ns),
              std::sqrt(sq_true.x() / ns), std::sqrt(sq_true.y() / ns), std::sqrt(sq_true.z() / ns));
  std::printf("# gyro z scale-factor error: learnt %.4f (sigma %.4f), simulated %.4f\n", ins.filter().x.gyro_scale_z,
              std::sqrt(ins.filter().p(kGyroScaleZ, kGyroScaleZ)), simulated_gyro_z_scale(flight));
  std::printf("# thrust ratio proxy less the truth's (low-passed alike), off rest: mean %.4f, rms %.4f\n",
              sum_dr / std::max(n_dr, 1), std::sqrt(sq_dr / std::max(n_dr, 1)));
  return 0;
}
