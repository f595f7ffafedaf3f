// Prints the accuracy table of both position models on the nav drives, with and without GNSS
// outages: `build-ins/bin/ins_drive_report [data_dir]`.
#include <cstdio>
#include <string>

#include "drive_runner.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"

using namespace insd::ins;
using namespace insd::ins::testing;

namespace {

struct Drive {
  const char* folder;
  std::vector<Outage> outages;
};

template <typename Est>
void report(const char* model, const DriveData& data, const std::vector<Outage>& outages,
            const toml::table& options) {
  Est est;
  const insd::PluginConfig cfg{options, "report", "", insd::asl::site_info_of(data.info)};
  if (auto st = est.configure(cfg); !st) {
    std::printf("configure failed: %s\n", st.message().c_str());
    return;
  }
  const DriveRun run = run_drive(est, data, outages);
  const insd::eval::Evaluation ev = score(data, run);
  const auto& s = ev.scores;
  std::printf("%-5s %-9s horiz %.3f m (max %.2f)  vert %.3f m  vel %.3f m/s  roll %.3f  pitch %.3f"
              "  yaw %.3f deg  yaw(moving>2m/s) %.3f deg  scored %zu %s\n",
              model, outages.empty() ? "gnss" : "outages", s.horizontal_rmse_m, s.horizontal_max_m,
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
    toml::table none;
    toml::table reanchor{{"reanchor_on_fix", true}};
    if (only.empty() || only == "ins") {
      report<InsEstimator>("ins", data, {}, none);
      report<InsEstimator>("ins", data, d.outages, none);
    }
    if (only.empty() || only == "seed") {
      report<SeedPosition>("seed", data, {}, none);
      report<SeedPosition>("seed", data, d.outages, reanchor);
    }
  }
  return 0;
}
