// insd's NavState -> PX4's VehicleOdometry and AuxGlobalPosition (interfaces/dds/px4_msgs.idl).
//
// PX4's frames are insd's own (world NED, body FRD, Hamilton w-first q body -> world), so nothing
// is permuted here, unlike the ROS messages: what changes is the frame *label* (NED when the
// heading is referenced, FRD world when it is free-running), float precision, NaN for every part
// the estimate does not have (PX4's rule: position, q[0], velocity, angular_velocity), and the
// clock (microseconds of the agent host's CLOCK_REALTIME, see px4_clock.hpp).
#pragma once

#include <cstdint>

#include "insd/records.hpp"
#include "px4_msgs.h"

namespace insd::px4 {

// px4_msgs constants (VehicleOdometry.msg, AuxGlobalPosition.msg).
inline constexpr std::uint8_t kPoseFrameNed = 1;
inline constexpr std::uint8_t kPoseFrameFrd = 2;
inline constexpr std::uint8_t kVelocityFrameNed = 1;
inline constexpr std::uint8_t kAgpSourceEstimator = 6;

// VehicleOdometry.quality from the estimate's health: 0 = not usable (PX4's "invalid"), 100 = a
// healthy primary with every aiding accepted; the lowest that applies:
//   0 no valid attitude; 1 numerical fault caught; 10 initialising (heading not yet referenced);
//   25 dead reckoning (GNSS lost); 50 an aiding rejected or disturbed (GNSS, magnetometer) or the
//   covariance at its bound; 75 running on the fallback estimator; else 100.
// EKF2_EV_QMIN sets the lowest quality PX4 fuses.
std::int8_t px4_quality(const NavState& nav);

// Variances of small rotations about the NED axes -> about the body axes (diagonal of
// R^T diag(v) R, R = R_nb), what VehicleOdometry.orientation_variance holds.
Vec3 body_orientation_variance(const Quat& q_nb, const Vec3& att_var_ned_rad2);

// timestamp_us: publication time; sample_us: the estimate's validity time (both agent clock).
void fill_vehicle_odometry(const NavState& nav, std::uint64_t timestamp_us, std::uint64_t sample_us,
                           px4_msgs_msg_dds__VehicleOdometry_& out);

// Returns false when there is no position to send (PX4 would ignore an all-NaN sample).
bool fill_aux_global_position(const NavState& nav, std::uint64_t timestamp_us, std::uint64_t sample_us,
                              std::uint8_t id, px4_msgs_msg_dds__AuxGlobalPosition_& out);

}  // namespace insd::px4
