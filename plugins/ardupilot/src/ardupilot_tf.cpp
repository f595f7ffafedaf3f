#include "insd/ardupilot/ardupilot_tf.hpp"

#include <cmath>

#include "insd/dds/ros_messages.hpp"
#include "insd/local_position.hpp"

namespace insd::ardupilot {

bool fill_odom_transform(const NavState& nav, std::int64_t stamp_utc_ns,
                         geometry_msgs_msg_dds__TransformStamped_& transform, tf2_msgs_msg_dds__TFMessage_& out) {
  // The translation is the continuous local position: odom_ned_m when finite, else p_ned_m
  // (insd/local_position.hpp states the rule once for every odometry output).
  const LocalPosition local = local_position(nav);
  if ((nav.validity & kNavAttitudeValid) == 0 || !local.valid) return false;
  for (const double v : {nav.q_nb[0], nav.q_nb[1], nav.q_nb[2], nav.q_nb[3]}) {
    if (!std::isfinite(v)) return false;
  }
  dds::fill_time(dds::Utc{stamp_utc_ns, dds::UtcSource::kRealtime}, transform.header.stamp);
  transform.header.frame_id = const_cast<char*>(kOdomFrame);  // dds_write only reads it
  transform.child_frame_id = const_cast<char*>(kBaseLinkFrame);
  transform.transform.translation.x = local.p_ned_m[0];
  transform.transform.translation.y = -local.p_ned_m[1];
  transform.transform.translation.z = -local.p_ned_m[2];
  transform.transform.rotation.w = nav.q_nb[0];
  transform.transform.rotation.x = nav.q_nb[1];
  transform.transform.rotation.y = -nav.q_nb[2];
  transform.transform.rotation.z = -nav.q_nb[3];
  out.transforms._buffer = &transform;
  out.transforms._length = 1;
  out.transforms._maximum = 1;
  out.transforms._release = false;
  return true;
}

}  // namespace insd::ardupilot
