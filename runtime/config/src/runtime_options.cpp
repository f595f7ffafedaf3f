// The runtime's own config sections, declared with the same OptionSpec tables as the plugins'
// options: one validator, and `insd --describe runtime` documents exactly what is accepted.
#include "insd/config/service_config.hpp"

#include <cstdlib>
#include <span>
#include <stdexcept>
#include <string>

namespace insd::config {
namespace {

using insd::OptionSpec;
using insd::OptionType;

constexpr OptionSpec kRuntime[] = {
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "100.0",
     .meaning = "estimator cycle rate", .min = 1.0, .max = 2000.0},
    {.key = "priority", .type = OptionType::kInteger, .default_toml = "80",
     .meaning = "SCHED_FIFO priority of the estimator thread", .min = 1, .max = 99},
    {.key = "cpu", .type = OptionType::kInteger, .default_toml = "-1",
     .meaning = "CPU the estimator thread is pinned to (-1 = no affinity)", .min = -1, .max = 1023},
    {.key = "lock_memory", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "mlockall() so the real-time thread never page-faults"},
    {.key = "plugin_path", .type = OptionType::kStringArray, .default_toml = "[]",
     .meaning = "plugin directories (relative ones from this file's folder), searched after "
                "INSD_PLUGIN_PATH"},
    {.key = "mode", .type = OptionType::kEnum, .default_toml = "\"auto\"",
     .meaning = "realtime: wall clock; lockstep: the data's clock (deterministic replay); auto: "
                "lockstep when every source runs as fast as possible",
     .choices = "auto|realtime|lockstep"},
    {.key = "log_level", .type = OptionType::kEnum, .default_toml = "\"info\"",
     .meaning = "least severe log message shown",
     .choices = "trace|debug|info|warn|error|critical|off"},
    {.key = "diagnostics_period_s", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "interval between Diagnostics records", .min = 0.01, .max = 3600.0},
    {.key = "state_file", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "estimator state (biases, field reference) saved here and loaded at start, so a "
                "restart does not begin from zero bias (\"\" = not kept)"},
    {.key = "state_save_period_s", .type = OptionType::kFloat, .default_toml = "60.0",
     .meaning = "interval between saves of the estimator state (and once at a clean exit)",
     .min = 1.0, .max = 86400.0},
};

constexpr OptionSpec kCalibration[] = {
    {.key = "mag_offset_uT", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "hard-iron offset subtracted from the raw field", .min = -5000.0, .max = 5000.0,
     .length = 3},
    {.key = "mag_soft_iron", .type = OptionType::kMatrix,
     .default_toml = "[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
     .meaning = "soft-iron matrix applied after the offset", .min = -100.0, .max = 100.0,
     .length = 3},
    {.key = "gyro_bias_rad_s", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "gyro bias subtracted from the raw rate", .min = -1.0, .max = 1.0, .length = 3},
    {.key = "accel_offset_m_s2", .type = OptionType::kFloatArray,
     .default_toml = "[0.0, 0.0, 0.0]", .meaning = "accelerometer offset subtracted first",
     .min = -20.0, .max = 20.0, .length = 3},
    {.key = "accel_scale", .type = OptionType::kFloatArray, .default_toml = "[1.0, 1.0, 1.0]",
     .meaning = "per-axis accelerometer scale applied after the offset", .min = 0.5, .max = 2.0,
     .length = 3},
};

// Ring capacities are powers of two (checked after validation: a range cannot say that).
constexpr OptionSpec kSourceGeneric[] = {
    {.key = "plugin", .type = OptionType::kString, .default_toml = nullptr,
     .meaning = "source plugin name (libinsd_<plugin>.so)"},
    {.key = "name", .type = OptionType::kString, .default_toml = "",
     .meaning = "name in diagnostics and messages (default: the plugin name)"},
    {.key = "mounting", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "roll, pitch, yaw (deg) from the sensor's axes to body FRD", .min = -360.0,
     .max = 360.0, .length = 3},
    {.key = "calibration", .type = OptionType::kTable, .default_toml = "{}",
     .meaning = "sensor calibration applied by the runtime (written by insd-calibrate)",
     .children = kCalibration, .n_children = std::size(kCalibration)},
    {.key = "ring_capacity", .type = OptionType::kInteger, .default_toml = "1024",
     .meaning = "records buffered between the source and the estimator (a power of two)",
     .min = 2, .max = 1 << 20},
    {.key = "priority", .type = OptionType::kInteger, .default_toml = "0",
     .meaning = "SCHED_FIFO priority of the source thread (0 = normal scheduling)", .min = 0,
     .max = 99},
    {.key = "cpu", .type = OptionType::kInteger, .default_toml = "-1",
     .meaning = "CPU the source thread is pinned to (-1 = no affinity)", .min = -1, .max = 1023},
    {.key = "required", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "stop the service when this source fails (false: carry on without it)"},
};

constexpr OptionSpec kSinkGeneric[] = {
    {.key = "plugin", .type = OptionType::kString, .default_toml = nullptr,
     .meaning = "sink plugin name (libinsd_<plugin>.so)"},
    {.key = "name", .type = OptionType::kString, .default_toml = "",
     .meaning = "name in diagnostics and messages (default: the plugin name)"},
    {.key = "ring_capacity", .type = OptionType::kInteger, .default_toml = "4096",
     .meaning = "records buffered between the estimator and the sink (a power of two)", .min = 2,
     .max = 1 << 20},
    {.key = "priority", .type = OptionType::kInteger, .default_toml = "0",
     .meaning = "SCHED_FIFO priority of the sink thread (0 = normal scheduling)", .min = 0,
     .max = 99},
    {.key = "cpu", .type = OptionType::kInteger, .default_toml = "-1",
     .meaning = "CPU the sink thread is pinned to (-1 = no affinity)", .min = -1, .max = 1023},
};

constexpr OptionSpec kSupervisor[] = {
    {.key = "disagreement_deg", .type = OptionType::kFloat, .default_toml = "15.0",
     .meaning = "primary/fallback attitude difference counted as disagreement", .min = 0.1,
     .max = 180.0},
    {.key = "disagreement_s", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "how long they must disagree before switching to the fallback", .min = 0.0,
     .max = 600.0},
    {.key = "recovery_s", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "how long the primary must be healthy again before switching back", .min = 0.0,
     .max = 3600.0},
    {.key = "max_update_us", .type = OptionType::kFloat, .default_toml = "2000.0",
     .meaning = "an estimator update longer than this counts as a fault", .min = 1.0,
     .max = 1.0e6},
    {.key = "innovation_window_s", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "window over which innovation test ratios are judged", .min = 0.01, .max = 600.0},
    {.key = "innovation_limit", .type = OptionType::kFloat, .default_toml = "3.0",
     .meaning = "mean innovation test ratio over the window that counts as a fault", .min = 0.1,
     .max = 1000.0},
};

// Sub-tables [estimator.<plugin>] are not declared here: they are validated against the named
// estimator plugin's own options.
constexpr OptionSpec kEstimator[] = {
    {.key = "primary", .type = OptionType::kString, .default_toml = nullptr,
     .meaning = "estimator plugin whose output is published"},
    {.key = "fallback", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "estimator run beside the primary and switched to when it fails (\"\" = none)"},
    {.key = "declination_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "magnetic declination, overriding what the source reports", .min = -180.0,
     .max = 180.0},
    {.key = "vehicle", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "what carries the sensors (decides the motion models): default what the first source "
                "declares (a data set's vehicle, the simulator's robot), else generic",
     .choices = "generic|multirotor|ground"},
    {.key = "supervisor", .type = OptionType::kTable, .default_toml = "{}",
     .meaning = "failover supervisor", .children = kSupervisor,
     .n_children = std::size(kSupervisor)},
};

// A declared float default, as a number (the declaration is the only place it is written).
double declared_default(std::span<const OptionSpec> specs, std::string_view key) {
  for (const OptionSpec& s : specs)
    if (s.key == key && s.default_toml != nullptr) return std::strtod(s.default_toml, nullptr);
  throw std::logic_error("no declared default for " + std::string(key));
}

}  // namespace

SupervisorConfig supervisor_defaults() {
  return SupervisorConfig{
      .disagreement_deg = declared_default(kSupervisor, "disagreement_deg"),
      .disagreement_s = declared_default(kSupervisor, "disagreement_s"),
      .recovery_s = declared_default(kSupervisor, "recovery_s"),
      .max_update_us = declared_default(kSupervisor, "max_update_us"),
      .innovation_window_s = declared_default(kSupervisor, "innovation_window_s"),
      .innovation_limit = declared_default(kSupervisor, "innovation_limit"),
  };
}

insd::OptionTable runtime_options() { return insd::options_of(kRuntime); }
insd::OptionTable source_generic_options() { return insd::options_of(kSourceGeneric); }
insd::OptionTable sink_generic_options() { return insd::options_of(kSinkGeneric); }
insd::OptionTable estimator_options() { return insd::options_of(kEstimator); }
insd::OptionTable calibration_options() { return insd::options_of(kCalibration); }
insd::OptionTable supervisor_options() { return insd::options_of(kSupervisor); }

}  // namespace insd::config
