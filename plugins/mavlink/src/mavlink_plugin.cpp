// Registers the MAVLink sink (ODOMETRY + HEARTBEAT to ArduPilot over UDP or serial) with the
// runtime's plugin loader.
#include "insd/mavlink_sink/mavlink_sink.hpp"

INSD_REGISTER_PLUGIN(kSink, insd::mavlink_sink::MavlinkSink, "mavlink", "1.0",
                     "MAVLink 2 ODOMETRY + HEARTBEAT to a flight controller (ArduPilot) over UDP or a serial port",
                     insd::mavlink_sink::kMavlinkOptions)
