// A trivial Source for the loader and config tests. Its options cover every OptionType, so the
// config tests exercise the validator through a real plugin descriptor.
#include <cstdint>

#include "insd/plugin.hpp"

// Live instance count, read by the tests through dlsym to prove create/destroy really ran.
extern "C" {
__attribute__((visibility("default"))) int insd_test_live_instances = 0;
}

namespace {

constexpr insd::OptionSpec kFilter[] = {
    {.key = "cutoff_hz", .type = insd::OptionType::kFloat, .default_toml = "20.0",
     .meaning = "low-pass cutoff", .min = 1.0, .max = 500.0},
    {.key = "order", .type = insd::OptionType::kInteger, .default_toml = "2",
     .meaning = "filter order", .min = 1, .max = 8},
};

constexpr insd::OptionSpec kChannel[] = {
    {.key = "id", .type = insd::OptionType::kInteger, .default_toml = nullptr,
     .meaning = "channel number", .min = 0, .max = 15},
    {.key = "scale", .type = insd::OptionType::kFloat, .default_toml = "1.0",
     .meaning = "channel scale", .min = 0.0, .max = 10.0},
};

constexpr insd::OptionSpec kOptions[] = {
    {.key = "device", .type = insd::OptionType::kString, .default_toml = nullptr,
     .meaning = "device path"},
    {.key = "rate_hz", .type = insd::OptionType::kFloat, .default_toml = "100",
     .meaning = "output rate", .min = 1.0, .max = 2000.0},
    {.key = "chip", .type = insd::OptionType::kEnum, .default_toml = "\"mpu9250\"",
     .meaning = "sensor chip", .choices = "mpu9250|icm20948|bmi088"},
    {.key = "enabled", .type = insd::OptionType::kBool, .default_toml = "true",
     .meaning = "produce records"},
    {.key = "gains", .type = insd::OptionType::kFloatArray, .default_toml = "[1, 1, 1]",
     .meaning = "per-axis gain", .min = 0.0, .max = 10.0, .length = 3},
    {.key = "counts", .type = insd::OptionType::kIntegerArray, .default_toml = "[]",
     .meaning = "counter moduli", .min = 1, .max = 1000},
    {.key = "tags", .type = insd::OptionType::kStringArray, .default_toml = "[]",
     .meaning = "free-form labels"},
    {.key = "windows", .type = insd::OptionType::kPairArray, .default_toml = "",
     .meaning = "time windows [start_s, end_s]", .min = 0.0, .max = 1.0e6},
    {.key = "rotation", .type = insd::OptionType::kMatrix,
     .default_toml = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", .meaning = "axis rotation",
     .min = -1.0, .max = 1.0, .length = 3},
    {.key = "speed", .type = insd::OptionType::kNumberOrKeyword, .default_toml = "1",
     .meaning = "replay speed or \"max\"", .min = 0.01, .max = 100.0, .choices = "max"},
    {.key = "filter", .type = insd::OptionType::kTable, .default_toml = "{}",
     .meaning = "input filter", .children = kFilter, .n_children = std::size(kFilter)},
    {.key = "channels", .type = insd::OptionType::kTableArray, .default_toml = "[]",
     .meaning = "input channels", .children = kChannel, .n_children = std::size(kChannel)},
};

class TestSource final : public insd::Source {
 public:
  TestSource() { ++insd_test_live_instances; }
  ~TestSource() override { --insd_test_live_instances; }
  insd::Status configure(const insd::PluginConfig& config) override {
    if (!config.options.contains("device")) return insd::Status::error("no device");
    return insd::Status::ok();
  }
  insd::Status run(insd::SourceContext&) override { return insd::Status::ok(); }
};

}  // namespace

INSD_REGISTER_PLUGIN(kSource, TestSource, "test_source", "0.1", "test source for the loader",
                     kOptions)
