#include "uav_flight_runner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/ins/ins_estimator.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "multirotor_fixture.hpp"

namespace insd::ins::testing {

UavFlight fly_uav(const std::string& overrides) {
  UavFlight f;
  sim::SimSource sim;
  const Status st = sim::testing::configure_uav(sim, overrides);
  EXPECT_TRUE(st.is_ok()) << st.message();
  f.site = sim.site_info();
  sim::testing::CollectingContext ctx(true);
  const Status r = sim.run(ctx);
  EXPECT_TRUE(r.is_ok()) << r.message();
  f.records = std::move(ctx.records);
  return f;
}

UavFlight fly_uav_file(const std::string& path) {
  const toml::table file = toml::parse_file(path);
  const toml::table* source = file["source"][0].as_table();
  EXPECT_NE(source, nullptr) << path << " has no [[source]]";
  if (source == nullptr) return {};
  // One key per line, as fly_uav() reads its overrides; the service-only keys stay config's.
  std::string overrides;
  for (auto&& [key, value] : *source) {
    if (key == "plugin" || key == "name" || key == "speed" || key == "ring_capacity") continue;
    toml::table one;
    one.insert(key, value);
    std::ostringstream line;
    line << toml::toml_formatter(one, toml::format_flags::none);
    overrides += line.str() + "\n";
  }
  return fly_uav(overrides);
}

UavRun run_ins(const UavFlight& flight, VehicleKind vehicle, const std::string& ins_options) {
  UavRun run;
  const toml::table options = toml::parse(ins_options);
  // As the service configures it: the flight's site (the simulated chip's noise preset) with the
  // vehicle under test.
  SiteInfo site = flight.site;
  site.vehicle = vehicle;
  InsParams p{};
  const Status st = load_ins_params(options, site, p);
  EXPECT_TRUE(st.is_ok()) << st.message();
  InsEstimator ins;
  ins.configure(p, site);
  std::int64_t last_fix_ns = 0;
  NavState nav{};
  for (const SensorRecord& r : flight.records) {
    switch (r.kind) {
      case RecordKind::kImu: ins.on_imu(r.imu); break;
      case RecordKind::kMag: ins.on_mag(r.mag); break;
      case RecordKind::kBaro: ins.on_baro(r.baro); break;  // the service fuses it: so must the harness
      case RecordKind::kGnss:
        if (last_fix_ns != 0 && r.gnss.t_ns - last_fix_ns > run.outage_end_ns - run.outage_start_ns) {
          run.outage_start_ns = last_fix_ns;
          run.outage_end_ns = r.gnss.t_ns;
        }
        last_fix_ns = r.gnss.t_ns;
        ins.on_gnss(r.gnss);
        break;
      case RecordKind::kTruth: {
        ins.output(nav);
        if ((nav.validity & kNavPositionValid) == 0 || (nav.validity & kNavVelocityValid) == 0) break;
        UavSample s;
        s.t_ns = r.truth.t_ns;
        s.p_est_ned_m = navmath::to_eigen(nav.p_ned_m);
        s.p_true_ned_m = navmath::to_eigen(r.truth.p_ned_m);
        s.v_est_ned_m_s = navmath::to_eigen(nav.v_ned_m_s);
        s.v_true_ned_m_s = navmath::to_eigen(r.truth.v_ned_m_s);
        s.q_nb_true = navmath::to_eigen(r.truth.q_nb);
        s.q_nb_est = navmath::to_eigen(nav.q_nb);
        s.r_nb_true = s.q_nb_true.toRotationMatrix();
        s.wind_est_ned_m_s = navmath::to_eigen(nav.wind_ned_m_s);
        s.accel_bias_est_m_s2 = ins.filter().x.accel_bias_m_s2;
        s.drag_coeff_est_1_s = ins.filter().x.drag_coeff_1_s;
        s.drag_ratio = ins.core().state().drag_ratio;
        s.drag_fused = ins.core().state().drag_fused;
        s.dead_reckoning = (nav.health & kHealthDeadReckoning) != 0;
        s.at_rest = ins.core().state().at_rest;
        run.samples.push_back(s);
        break;
      }
      default: break;
    }
  }
  run.drag_coeff_1_s = ins.filter().x.drag_coeff_1_s;
  run.gyro_scale_z = ins.filter().x.gyro_scale_z;
  run.gyro_scale_z_sd = std::sqrt(ins.filter().p(kGyroScaleZ, kGyroScaleZ));
  return run;
}

double simulated_gyro_z_scale(const UavFlight& f) {
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  int n = 0;
  bool have_truth = false, have_gyro = false;
  Eigen::Quaterniond q_prev = Eigen::Quaterniond::Identity();
  std::int64_t t_truth_ns = 0;
  double true_rate_z = 0.0, gyro_prev_z = 0.0;
  for (const SensorRecord& r : f.records) {
    if (r.kind == RecordKind::kTruth) {
      const Eigen::Quaterniond q = navmath::to_eigen(r.truth.q_nb);
      if (have_truth && r.truth.t_ns > t_truth_ns) {
        true_rate_z = navmath::quat_log(q_prev.conjugate() * q).z() / (static_cast<double>(r.truth.t_ns - t_truth_ns) * 1e-9);
      }
      have_truth = true;
      q_prev = q;
      t_truth_ns = r.truth.t_ns;
    } else if (r.kind == RecordKind::kImu) {
      // The truth's step ends at this sample: the gyro's mean over the step is the trapezoid.
      const double g = r.imu.gyro_rad_s[2];
      if (have_gyro) {
        const double x = true_rate_z, y = 0.5 * (g + gyro_prev_z) - true_rate_z;
        sx += x, sy += y, sxx += x * x, sxy += x * y;
        ++n;
      }
      gyro_prev_z = g;
      have_gyro = true;
    }
  }
  const double nn = static_cast<double>(n);
  return (sxy - sx * sy / nn) / (sxx - sx * sx / nn);
}

double outage_end_error_m(const UavRun& run) {
  double e = std::nan("");
  for (const UavSample& s : run.samples) {
    if (s.t_ns >= run.outage_end_ns) break;
    e = (s.p_est_ned_m - s.p_true_ned_m).head<2>().norm();
  }
  return e;
}

double horizontal_rmse_m(const UavRun& run, std::int64_t from_ns, std::int64_t to_ns) {
  double sum = 0.0;
  int n = 0;
  for (const UavSample& s : run.samples) {
    if (s.t_ns < from_ns || s.t_ns >= to_ns) continue;
    sum += (s.p_est_ned_m - s.p_true_ned_m).head<2>().squaredNorm();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : std::nan("");
}

UavScores score_run(const UavRun& run) {
  double h = 0.0, v = 0.0, a = 0.0;
  for (const UavSample& s : run.samples) {
    h += (s.p_est_ned_m - s.p_true_ned_m).head<2>().squaredNorm();
    v += (s.v_est_ned_m_s - s.v_true_ned_m_s).squaredNorm();
    const double angle_rad = Eigen::AngleAxisd(s.q_nb_true.conjugate() * s.q_nb_est).angle();
    a += angle_rad * angle_rad;
  }
  const double n = static_cast<double>(std::max<std::size_t>(run.samples.size(), 1));
  return {std::sqrt(h / n), std::sqrt(v / n), navmath::rad_to_deg(std::sqrt(a / n))};
}

}  // namespace insd::ins::testing
