// An estimator for the runtime's own tests: integrates the gyro's yaw rate, and can be told to
// sleep past the cycle budget every n-th output (to exercise the deadline monitor).
#include <time.h>

#include <cmath>

#include "../../support/gyro_yaw.hpp"
#include "insd/plugin.hpp"

#ifndef TEST_ESTIMATOR_NAME
#define TEST_ESTIMATOR_NAME "test_gyro"
#endif

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "sleep_every", .type = insd::OptionType::kInteger, .default_toml = "0", .meaning = "sleep in every n-th output() (0 = never)", .min = 0},
    {.key = "sleep_ms", .type = insd::OptionType::kFloat, .default_toml = "0.0", .meaning = "how long", .min = 0, .max = 1000},
};

class TestGyroEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    sleep_every_ = cfg.options["sleep_every"].value_or(std::int64_t{0});
    sleep_ms_ = cfg.options["sleep_ms"].value_or(0.0);
    return insd::Status::ok();
  }
  void on_imu(const insd::ImuSample& s) override { yaw_.on_imu(s); }
  void on_mag(const insd::MagSample&) override {}
  void on_gnss(const insd::GnssFix&) override {}
  void output(insd::NavState& out) const override {
    if (sleep_every_ > 0 && ++outputs_ % sleep_every_ == 0) {
      const auto ns = static_cast<long>(sleep_ms_ * 1e6);
      const timespec ts{ns / 1'000'000'000, ns % 1'000'000'000};
      nanosleep(&ts, nullptr);
    }
    yaw_.output(out);
  }
  void reinitialise(const insd::NavState& from) override { yaw_.yaw_rad = from.euler_rad[2]; }

 private:
  std::int64_t sleep_every_ = 0;
  double sleep_ms_ = 0;
  mutable std::int64_t outputs_ = 0;
  insd::test::GyroYaw yaw_;
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, TestGyroEstimator, TEST_ESTIMATOR_NAME, "1.0", "runtime test estimator", kOptions)
