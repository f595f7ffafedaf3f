// The whole service configuration (config/*.toml), parsed and validated before anything starts.
//
// Every section is checked against a declared OptionSpec table: the runtime's own sections here
// (runtime_options() and friends, printable with `insd --describe runtime`), each plugin's table
// against the options its descriptor declares. All problems are collected, not just the first,
// so one `insd --check-config` run shows everything to fix.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "insd/config/issue.hpp"
#include "insd/loader/plugin_loader.hpp"
#include "insd/options.hpp"
#include "insd/records.hpp"

namespace insd::config {

// [source.calibration], applied by the runtime:
//   mag = soft_iron * (raw - offset); gyro = raw - bias; accel = scale .* (raw - offset)
struct Calibration {
  insd::Vec3 mag_offset_uT{0, 0, 0};
  std::array<insd::Vec3, 3> mag_soft_iron{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  insd::Vec3 gyro_bias_rad_s{0, 0, 0};
  insd::Vec3 accel_offset_m_s2{0, 0, 0};
  insd::Vec3 accel_scale{1, 1, 1};
};

struct SourceConfig {
  std::string plugin, name;
  toml::table options;  // the plugin's own keys, validated, defaults filled in
  Calibration calibration;
  insd::Vec3 mounting_deg{0, 0, 0};  // roll, pitch, yaw from the chip's axes to body FRD
  std::size_t ring_capacity = 1024;
  int priority = 0;  // SCHED_FIFO priority of the source thread; 0 = normal scheduling
  int cpu = -1;      // CPU affinity; -1 = none
  bool required = true;
};

struct SinkConfig {
  std::string plugin, name;
  toml::table options;
  std::size_t ring_capacity = 4096;
  int priority = 0;
  int cpu = -1;
};

// [estimator.supervisor]. No defaults of its own: they are declared once, with the options
// (runtime_options.cpp), and supervisor_defaults() reads them from there.
struct SupervisorConfig {
  double disagreement_deg;
  double disagreement_s;
  double recovery_s;
  double max_update_us;
  double innovation_window_s;
  double innovation_limit;
};
SupervisorConfig supervisor_defaults();

struct EstimatorConfig {
  std::string primary, fallback;  // fallback "" = none; primary "" = no estimator at all
  toml::table primary_options, fallback_options;
  SupervisorConfig supervisor = supervisor_defaults();
  double declination_deg = insd::kNaN;  // overrides the source's SiteInfo when set
  std::optional<insd::VehicleKind> vehicle;  // overrides what the first source declares when set
};

struct RuntimeConfig {
  double rate_hz = 100;
  int priority = 80;
  int cpu = -1;
  bool lock_memory = true;
  std::vector<std::string> plugin_path;  // resolved against the config file's folder
  std::string mode = "auto";             // auto | realtime | lockstep
  std::string log_level = "info";
  double diagnostics_period_s = 1.0;
  std::string state_file;             // "" = estimator state not kept across restarts
  double state_save_period_s = 60.0;
};

struct ServiceConfig {
  std::string path;
  RuntimeConfig runtime;
  std::vector<SourceConfig> sources;
  EstimatorConfig estimator;
  std::vector<SinkConfig> sinks;
};

struct LoadResult {
  std::optional<ServiceConfig> config;  // set only when there are no issues
  std::vector<Issue> issues;            // in file order
};

// Reads, parses and validates `path`. The loader's config path is set from [runtime]
// plugin_path before any plugin is looked up.
LoadResult load_service_config(const std::string& path, loader::PluginLoader& loader);
LoadResult parse_service_config(std::string_view toml_text, std::string_view path_for_messages,
                                loader::PluginLoader& loader);

// The runtime's own sections, declared like a plugin's options.
insd::OptionTable runtime_options();
insd::OptionTable source_generic_options();
insd::OptionTable sink_generic_options();
insd::OptionTable estimator_options();
insd::OptionTable calibration_options();
insd::OptionTable supervisor_options();

}  // namespace insd::config
