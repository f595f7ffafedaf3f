// Reads a position model's TOML options into its parameter struct, against the model's declared
// option table: one place for the type conversions and the range checks, so every model (ins,
// seed) reads its options the same way.
//
// The runtime validates a config against the declared table before any plugin sees it; configs
// built in code (tests, tools) arrive unvalidated, so each value is checked again here. Reading a
// key the table does not declare is a programming error, reported like a bad value, so the table
// and the struct cannot drift apart silently. Absent keys leave the struct's default.
#pragma once

#include <string>

#include <Eigen/Core>
#include <toml++/toml.h>

#include "insd/options.hpp"
#include "insd/status.hpp"

namespace insd::ins {

class OptionReader {
 public:
  OptionReader(const toml::table& table, insd::OptionTable specs) : table_(table), specs_(specs) {}

  void read(const char* key, double& value);
  void read(const char* key, int& value);
  void read(const char* key, bool& value);
  void read(const char* key, std::string& value);  // kString / kEnum (checked against its choices)
  void read(const char* key, Eigen::Vector3d& value);

  // The first problem met, or ok.
  insd::Status status() const;

 private:
  const insd::OptionSpec* declared(const char* key);
  bool in_range(const insd::OptionSpec& spec, double v);
  void fail(const char* key, const std::string& expected);

  const toml::table& table_;
  insd::OptionTable specs_;
  std::string error_;
};

// The rest detector's options, declared once for every model that detects rest.
inline constexpr insd::OptionSpec kRestWindowOption{
    .key = "rest_window_s", .type = insd::OptionType::kFloat, .default_toml = "0.5",
    .meaning = "averaging window of the rest detector (s)", .min = 0.05, .max = 10.0};
inline constexpr insd::OptionSpec kRestGyroStdOption{
    .key = "rest_gyro_std_rad_s", .type = insd::OptionType::kFloat, .default_toml = "0.02",
    .meaning = "gyro spread below which the IMU looks at rest (rad/s)", .min = 1e-5, .max = 1.0};
inline constexpr insd::OptionSpec kRestAccelStdOption{
    .key = "rest_accel_std_m_s2", .type = insd::OptionType::kFloat, .default_toml = "0.15",
    .meaning = "accelerometer spread below which the IMU looks at rest (m/s^2)", .min = 1e-4,
    .max = 5.0};

}  // namespace insd::ins
