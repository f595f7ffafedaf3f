// insd's NavState -> the odom -> base_link transform ArduPilot's DDS reads (tf2_msgs/TFMessage).
//
// ArduPilot's AP_DDS_External_Odom::convert_transform takes translation (x, -y, -z) and rotation
// (w, x, -y, -z) as NED and FRD: it reads the ROS transform as a body FLU (x forward, y left, z
// up) in an odom frame whose x is north, y west and z up (NWU), not REP-103's ENU. So the one
// conversion here is the 180 deg turn about x, C = diag(1, -1, -1), on both frames:
// p_nwu = C p_ned, R_nwu_flu = C R_ned_frd C, i.e. q (w, x, y, z) -> (w, x, -y, -z), which
// ArduPilot's conversion undoes exactly. ArduPilot assumes no resets on odom (REP-105) and no
// error (TF has none): VISO_POS_M_NSE / VISO_YAW_M_NSE set its noise.
#pragma once

#include <string>

#include "insd/records.hpp"
#include "tf2_msgs.h"

namespace insd::ardupilot {

inline constexpr const char* kOdomFrame = "odom";        // AP_DDS_External_Odom::is_odometry_frame
inline constexpr const char* kBaseLinkFrame = "base_link";

// Fills the one transform of `out` (whose storage `transform` and the frame id strings are the
// caller's, alive until the write). False when the estimate has no valid attitude and position
// (ArduPilot fuses both from every transform, and TF cannot say "unknown").
bool fill_odom_transform(const NavState& nav, std::int64_t stamp_utc_ns,
                         geometry_msgs_msg_dds__TransformStamped_& transform, tf2_msgs_msg_dds__TFMessage_& out);

}  // namespace insd::ardupilot
