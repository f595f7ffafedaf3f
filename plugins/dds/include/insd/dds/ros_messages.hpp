// insd records -> ROS 2 messages (the C structs idlc generates from interfaces/dds/ros2_msgs.idl).
//
// Conventions of the ROS 2 messages, applied here:
//   - frames REP-103 (ENU world, FLU body), through ros_frames.hpp only;
//   - SI units: rad/s, m/s^2, tesla, metres;
//   - covariance all zeros = "not known"; element 0 = -1 = "this field carries no data";
//   - strings point into storage the caller keeps alive until the write (dds_write copies).
// Each fill_* returns false when the record cannot be expressed (non-finite where ROS needs a
// number): the caller drops and counts it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "insd/dds/publisher_counts.hpp"
#include "insd/dds/utc_clock.hpp"
#include "insd/records.hpp"
#include "ros2_msgs.h"

namespace insd::dds {

// A variance to stand for "not observed" where ROS has no flag for it (odometry position before
// the first fix): large enough that any fusion node ignores the value.
inline constexpr double kUnknownVariance = 1e9;

void fill_time(const Utc& utc, builtin_interfaces_msg_dds__Time_& out);

// `latest` gives the orientation (nullptr or not attitude-valid: orientation_covariance[0] = -1).
bool fill_imu(const ImuSample& s, const NavState* latest, const Utc& stamp, const std::string& frame_id,
              sensor_msgs_msg_dds__Imu_& out);
bool fill_mag(const MagSample& s, const Utc& stamp, const std::string& frame_id,
              sensor_msgs_msg_dds__MagneticField_& out);
// uere_m: the 1-sigma range error assumed to turn HDOP/VDOP into an approximated covariance.
bool fill_navsat(const GnssFix& fix, const Utc& stamp, const std::string& frame_id, double uere_m,
                 sensor_msgs_msg_dds__NavSatFix_& out);
bool fill_odom(const NavState& nav, const Utc& stamp, const std::string& world_frame_id,
               const std::string& body_frame_id, nav_msgs_msg_dds__Odometry_& out);

// diagnostic_msgs/DiagnosticStatus in C++ form (levels as in the message).
enum class DiagLevel : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };
struct DiagStatus {
  DiagLevel level = DiagLevel::kOk;
  std::string name;
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;
};

// One status for the estimator, one for the deadline monitor, one per source and sink, one for
// the DDS publisher itself.
std::vector<DiagStatus> diagnostic_statuses(const Diagnostics& d, const PublisherCounts& pub);

// Lays a list of statuses out as a DiagnosticArray_ whose pointers stay valid until the next build.
class DiagnosticArrayBuilder {
 public:
  const diagnostic_msgs_msg_dds__DiagnosticArray_& build(std::vector<DiagStatus> statuses, const Utc& stamp,
                                                         const std::string& frame_id);

 private:
  std::vector<DiagStatus> statuses_;
  std::vector<diagnostic_msgs_msg_dds__DiagnosticStatus_> c_statuses_;
  std::vector<std::vector<diagnostic_msgs_msg_dds__KeyValue_>> c_values_;
  std::string hardware_id_ = "insd";
  std::string frame_id_;
  diagnostic_msgs_msg_dds__DiagnosticArray_ msg_{};
};

}  // namespace insd::dds
