// What insd's estimate becomes on MAVLink: ODOMETRY and HEARTBEAT payloads.
//
// Frames, as ArduPilot's GCS_MAVLINK::handle_odometry (libraries/GCS_MAVLink/GCS_Common.cpp)
// accepts them: it drops every ODOMETRY whose frame_id is not MAV_FRAME_LOCAL_FRD or whose
// child_frame_id is not MAV_FRAME_BODY_FRD, rotates (vx, vy, vz) by q into its earth frame, and
// hands x, y, z and q to AP_VisualOdom as the external-navigation pose EKF3 fuses in NED. So:
//   - frame_id = MAV_FRAME_LOCAL_FRD with its axes on north, east, down: insd's local position
//     (odom_ned_m, else p_ned_m: insd/local_position.hpp) and q_nb (body FRD -> NED); a local FRD
//     frame whose forward is north is NED;
//   - child_frame_id = MAV_FRAME_BODY_FRD: the velocity is R_nb^T v_ned, the body FRD rates;
//   - pose_covariance: the diagonal of N, E, D (that position's variance) and of roll, pitch, yaw (att_var_rad2,
//     error angles about N, E, D); ArduPilot takes sqrt(c[0] + c[6] + c[11]) and
//     sqrt(c[15] + c[18] + c[20]) as the position and angle errors. NaN first when unknown.
//   - velocity_covariance: the NED velocity variances rotated into the body frame (a full 3x3
//     block), then the rate variances as the gyro bias's. NaN first when unknown.
//   - reset_counter = NavState.reset_counter; estimator_type MAV_ESTIMATOR_TYPE_GPS_INS;
//     quality (-1 failed, 1..100) from the health and validity: quality_percent().
#pragma once

#include <cstdint>

#include "insd/mavlink/frame.hpp"
#include "insd/mavlink/messages.hpp"
#include "insd/records.hpp"

namespace insd::mavlink_sink {

using OdometryPayload = mavlink::Payload<mavlink::kOdometry>;
using HeartbeatPayload = mavlink::Payload<mavlink::kHeartbeat>;

// Indices of the diagonal of a 6x6 row-major upper triangle (21 elements).
inline constexpr int kCovDiagonal[6] = {0, 6, 11, 15, 18, 20};

// -1 when the estimate must not be used (not aligned, attitude invalid, numerical fault, no
// position or velocity yet), else 1..100 falling with what the health flags say is missing or
// rejected: 30 at most while dead reckoning, 50 on the fallback, 20 without a referenced heading.
// ArduPilot's AP_VisualOdom fuses a message only when quality >= VISO_QUAL_MIN.
std::int8_t quality_percent(const NavState& nav);

// The MAV_STATE insd reports in its HEARTBEAT for this estimate (STANDBY while initialising).
std::uint8_t system_status(const NavState& nav);

// True when an ODOMETRY is worth sending: the attitude is valid.
bool publishable(const NavState& nav);

OdometryPayload odometry_payload(const NavState& nav);
HeartbeatPayload heartbeat_payload(std::uint8_t mav_state);

}  // namespace insd::mavlink_sink
