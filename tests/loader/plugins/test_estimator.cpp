// A trivial Estimator, built twice (test_estimator, test_fallback) so configs can name a primary
// and a fallback.
#include "insd/plugin.hpp"

#ifndef TEST_ESTIMATOR_NAME
#error "define TEST_ESTIMATOR_NAME"
#endif

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "gain", .type = insd::OptionType::kFloat, .default_toml = "0.5",
     .meaning = "correction gain", .min = 0.0, .max = 10.0},
    {.key = "mode", .type = insd::OptionType::kEnum, .default_toml = "\"fast\"",
     .meaning = "update mode", .choices = "fast|slow"},
};

class TestEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
  void on_imu(const insd::ImuSample&) override {}
  void on_mag(const insd::MagSample&) override {}
  void on_gnss(const insd::GnssFix&) override {}
  void output(insd::NavState& out) const override { out = insd::NavState{}; }
  void reinitialise(const insd::NavState&) override {}
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, TestEstimator, TEST_ESTIMATOR_NAME, "0.1",
                     "test estimator for the loader", kOptions)
