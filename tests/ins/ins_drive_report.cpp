// Prints the accuracy table of both position models on the nav drives, with and without GNSS
// outages: `build-ins/bin/ins_drive_report [data_dir]`.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>

#include "drive_runner.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"

using namespace insd::ins;
using namespace insd::ins::testing;

namespace {

struct Drive {
  const char* folder;
  std::vector<Outage> outages;
};

// The row's label: which start (cold / warm), with outages or not, with the what-if vertical velocity.
const char* run_label(bool warm, bool outages, bool what_if_vd) {
  if (what_if_vd) return warm ? "warm+vD" : "gnss+vD";
  if (warm) return outages ? "warm-out" : "warm";
  return outages ? "outages" : "gnss";
}

template <typename Est>
DriveRun report(const char* model, const DriveData& data, const std::vector<Outage>& outages,
                const toml::table& options, const LearntBiases* warm = nullptr,
                double what_if_vel_down_sigma_m_s = 0.0) {
  Est est;
  const insd::PluginConfig cfg{options, "report", "", insd::asl::site_info_of(data.info)};
  if (auto st = est.configure(cfg); !st) {
    std::printf("configure failed: %s\n", st.message().c_str());
    return {};
  }
  if constexpr (std::is_same_v<Est, InsEstimator>) {
    if (warm != nullptr) est.warm_start_biases(warm->gyro_rad_s, warm->accel_m_s2);
  }
  const DriveRun run = run_drive_with_vertical_velocity(est, data, outages, what_if_vel_down_sigma_m_s);
  if (const char* dump = std::getenv("INS_DUMP"); dump != nullptr && outages.empty()) {
    // Errors once a second, for looking at convergence: t roll pitch yaw (deg) horiz vert (m).
    std::FILE* f = std::fopen((std::string(dump) + "_" + model + ".txt").c_str(), "a");
    std::size_t j = 0;
    std::int64_t next = 0;
    for (const insd::NavState& n : run.nav) {
      if (n.t_ns < next) continue;
      next = n.t_ns + static_cast<std::int64_t>(std::atof(std::getenv("INS_DUMP_DT") ? std::getenv("INS_DUMP_DT") : "1") * 1e9);
      while (j < data.truth.size() && data.truth[j].t_ns < n.t_ns) ++j;
      if (j >= data.truth.size()) break;
      const auto& t = data.truth[j];
      const Eigen::Vector3d te = insd::navmath::euler_from_quat(t.q_nb);
      const insd::navmath::wgs84::Geodetic o{insd::navmath::deg_to_rad(data.info.origin_lat_deg),
                                             insd::navmath::deg_to_rad(data.info.origin_lon_deg),
                                             data.info.origin_alt_m};
      const Eigen::Vector3d p = insd::navmath::wgs84::ned_from_geodetic(
          o, {insd::navmath::deg_to_rad(n.lat_deg), insd::navmath::deg_to_rad(n.lon_deg), n.alt_m});
      std::fprintf(f, "%.1f %.3f %.3f %.3f %.3f %.3f  ba %.3f %.3f %.3f bg %.4f %.4f %.4f sd_vD %.4f sd_pD %.3f sd_th %.4f %.4f\n",
                   static_cast<double>(n.t_ns) * 1e-9,
                   insd::navmath::rad_to_deg(insd::navmath::wrap_pi(n.euler_rad[0] - te.x())),
                   insd::navmath::rad_to_deg(insd::navmath::wrap_pi(n.euler_rad[1] - te.y())),
                   insd::navmath::rad_to_deg(insd::navmath::wrap_pi(n.euler_rad[2] - te.z())),
                   std::hypot(p.x() - t.p_ned_m[0], p.y() - t.p_ned_m[1]), p.z() - t.p_ned_m[2],
                   n.accel_bias_m_s2[0], n.accel_bias_m_s2[1], n.accel_bias_m_s2[2],
                   n.gyro_bias_rad_s[0], n.gyro_bias_rad_s[1], n.gyro_bias_rad_s[2], std::sqrt(n.vel_var_m2_s2[2]), std::sqrt(n.pos_var_m2[2]), insd::navmath::rad_to_deg(std::sqrt(n.att_var_rad2[0])), insd::navmath::rad_to_deg(std::sqrt(n.att_var_rad2[1])));
    }
    std::fclose(f);
  }
  const insd::eval::Evaluation ev = score(data, run);
  const auto& s = ev.scores;
  std::printf("%-5s %-9s horiz %.3f m (max %.2f)  vert %.3f m  vel %.3f m/s  roll %.3f  pitch %.3f"
              "  yaw %.3f deg  yaw(moving>2m/s) %.3f deg  scored %zu %s\n",
              model, run_label(warm != nullptr, !outages.empty(), what_if_vel_down_sigma_m_s > 0.0),
              s.horizontal_rmse_m, s.horizontal_max_m,
              s.vertical_rmse_m, s.velocity_rmse_m_s, s.roll_rmse_deg, s.pitch_rmse_deg,
              s.yaw_rmse_deg, heading_rmse_moving_deg(data, run, 2.0), s.position_scored,
              ev.ok ? "" : ev.problem.c_str());
  if (!outages.empty()) {
    const auto errs = outage_errors(data, run, outages);
    double sum = 0.0, mx = 0.0;
    std::printf("      end-of-outage horizontal error:");
    for (std::size_t i = 0; i < errs.size(); ++i) {
      std::printf(" [%.0f-%.0f s] %.2f m", outages[i].start_s, outages[i].end_s,
                  errs[i].horizontal_m);
      sum += errs[i].horizontal_m;
      mx = std::max(mx, errs[i].horizontal_m);
    }
    std::printf("  mean %.2f m  max %.2f m\n", sum / static_cast<double>(errs.size()), mx);
  }
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path root = argc > 1 ? std::filesystem::path(argv[1]) : data_dir();
  const Drive drives[] = {
      {"nav/navego_synthetic_adis16405", {{100, 130}, {200, 230}, {300, 330}}},
      {"nav/gnss_ins_sim_mid_accuracy", {{250, 280}, {400, 430}, {550, 580}}},
  };
  const std::string only = argc > 2 ? argv[2] : "";
  for (const Drive& d : drives) {
    const DriveData data = load_drive(root / d.folder);
    std::printf("== %s\n", d.folder);
    toml::table none = argc > 3 ? toml::parse(argv[3]) : toml::table{};
    toml::table reanchor = none;
    reanchor.insert_or_assign("reanchor_on_fix", true);
    if (only.empty() || only == "ins") {
      const DriveRun cold = report<InsEstimator>("ins", data, {}, none);
      report<InsEstimator>("ins", data, d.outages, none);
      if (!cold.nav.empty()) {
        const LearntBiases warm = final_biases(cold);  // the state file's biases: a warm start
        report<InsEstimator>("ins", data, {}, none, &warm);
        // What-if: the vertical velocity NaveGo's own filter was given (its GNSS had Vd at
        // 0.05 m/s), which GGA + RMC do not carry.
        report<InsEstimator>("ins", data, {}, none, nullptr, 0.05);
        report<InsEstimator>("ins", data, {}, none, &warm, 0.05);
      }
    }
    if (only.empty() || only == "seed") {
      report<SeedPosition>("seed", data, {}, none);
      report<SeedPosition>("seed", data, d.outages, reanchor);
    }
  }
  return 0;
}
