// The messages insd sends, transcribed from mavlink/mavlink message_definitions/v1.0:
// HEARTBEAT (#0, minimal.xml), ODOMETRY (#331) and GPS_INPUT (#232, common.xml), fields in XML
// order; and the enum values of those files that insd uses.
#pragma once

#include <cstdint>

#include "insd/mavlink/message_def.hpp"

namespace insd::mavlink {

inline constexpr MessageDef kHeartbeat{0u, "HEARTBEAT", std::array{
    FieldDef{FieldType::kUint8, "type"},           // MAV_TYPE
    FieldDef{FieldType::kUint8, "autopilot"},      // MAV_AUTOPILOT
    FieldDef{FieldType::kUint8, "base_mode"},      // MAV_MODE_FLAG
    FieldDef{FieldType::kUint32, "custom_mode"},
    FieldDef{FieldType::kUint8, "system_status"},  // MAV_STATE
    FieldDef{FieldType::kUint8, "mavlink_version"},  // uint8_t_mavlink_version: hashed as uint8_t
}};

inline constexpr MessageDef kOdometry{331u, "ODOMETRY", std::array{
    FieldDef{FieldType::kUint64, "time_usec"},
    FieldDef{FieldType::kUint8, "frame_id"},        // MAV_FRAME of the pose
    FieldDef{FieldType::kUint8, "child_frame_id"},  // MAV_FRAME of the twist
    FieldDef{FieldType::kFloat, "x"},
    FieldDef{FieldType::kFloat, "y"},
    FieldDef{FieldType::kFloat, "z"},
    FieldDef{FieldType::kFloat, "q", 4},            // w, x, y, z
    FieldDef{FieldType::kFloat, "vx"},
    FieldDef{FieldType::kFloat, "vy"},
    FieldDef{FieldType::kFloat, "vz"},
    FieldDef{FieldType::kFloat, "rollspeed"},
    FieldDef{FieldType::kFloat, "pitchspeed"},
    FieldDef{FieldType::kFloat, "yawspeed"},
    FieldDef{FieldType::kFloat, "pose_covariance", 21},
    FieldDef{FieldType::kFloat, "velocity_covariance", 21},
    FieldDef{FieldType::kUint8, "reset_counter", 0, true},
    FieldDef{FieldType::kUint8, "estimator_type", 0, true},  // MAV_ESTIMATOR_TYPE
    FieldDef{FieldType::kInt8, "quality", 0, true},          // %: -1 failed, 0 unknown, 1..100
}};

inline constexpr MessageDef kGpsInput{232u, "GPS_INPUT", std::array{
    FieldDef{FieldType::kUint64, "time_usec"},
    FieldDef{FieldType::kUint8, "gps_id"},
    FieldDef{FieldType::kUint16, "ignore_flags"},   // GPS_INPUT_IGNORE_FLAGS
    FieldDef{FieldType::kUint32, "time_week_ms"},   // GPS time of week
    FieldDef{FieldType::kUint16, "time_week"},
    FieldDef{FieldType::kUint8, "fix_type"},        // 0-1 no fix, 2 2D, 3 3D, 4 DGPS, 5 RTK
    FieldDef{FieldType::kInt32, "lat"},             // degE7
    FieldDef{FieldType::kInt32, "lon"},             // degE7
    FieldDef{FieldType::kFloat, "alt"},             // m, MSL
    FieldDef{FieldType::kFloat, "hdop"},
    FieldDef{FieldType::kFloat, "vdop"},
    FieldDef{FieldType::kFloat, "vn"},              // m/s, NED
    FieldDef{FieldType::kFloat, "ve"},
    FieldDef{FieldType::kFloat, "vd"},
    FieldDef{FieldType::kFloat, "speed_accuracy"},  // m/s
    FieldDef{FieldType::kFloat, "horiz_accuracy"},  // m
    FieldDef{FieldType::kFloat, "vert_accuracy"},   // m
    FieldDef{FieldType::kUint8, "satellites_visible"},
    FieldDef{FieldType::kUint16, "yaw", 0, true},   // cdeg from north, 0 = unknown, 36000 = north
}};

// Enum values (common.xml / minimal.xml).
inline constexpr std::uint8_t kMavTypeOnboardController = 18;   // MAV_TYPE_ONBOARD_CONTROLLER
inline constexpr std::uint8_t kMavAutopilotInvalid = 8;         // MAV_AUTOPILOT_INVALID: not a flight controller
inline constexpr std::uint8_t kMavStateStandby = 3;             // MAV_STATE_STANDBY
inline constexpr std::uint8_t kMavStateActive = 4;              // MAV_STATE_ACTIVE
inline constexpr std::uint8_t kMavStateCritical = 5;            // MAV_STATE_CRITICAL
inline constexpr std::uint8_t kMavlinkVersion = 3;              // minimal.xml <version>
inline constexpr std::uint8_t kMavCompIdVisualInertialOdometry = 197;  // MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
inline constexpr std::uint8_t kMavFrameBodyFrd = 12;            // MAV_FRAME_BODY_FRD
inline constexpr std::uint8_t kMavFrameLocalFrd = 20;           // MAV_FRAME_LOCAL_FRD
inline constexpr std::uint8_t kMavEstimatorTypeVio = 3;         // MAV_ESTIMATOR_TYPE_VIO
inline constexpr std::uint8_t kMavEstimatorTypeGpsIns = 5;      // MAV_ESTIMATOR_TYPE_GPS_INS
// GPS_INPUT_IGNORE_FLAGS
inline constexpr std::uint16_t kGpsInputIgnoreAlt = 1;
inline constexpr std::uint16_t kGpsInputIgnoreHdop = 2;
inline constexpr std::uint16_t kGpsInputIgnoreVdop = 4;
inline constexpr std::uint16_t kGpsInputIgnoreVelHoriz = 8;
inline constexpr std::uint16_t kGpsInputIgnoreVelVert = 16;
inline constexpr std::uint16_t kGpsInputIgnoreSpeedAccuracy = 32;
inline constexpr std::uint16_t kGpsInputIgnoreHorizontalAccuracy = 64;
inline constexpr std::uint16_t kGpsInputIgnoreVerticalAccuracy = 128;

}  // namespace insd::mavlink
