// The dds sink's declared options (see options.hpp): what the runtime validates and --describe prints.
#pragma once

#include "insd/options.hpp"

namespace insd::dds {

inline constexpr OptionSpec kQosTopicOptions[] = {
    {.key = "reliability", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "reliable or best_effort (default: ROS 2's profile for the topic)",
     .choices = "reliable|best_effort"},
    {.key = "depth", .type = OptionType::kInteger, .default_toml = "",
     .meaning = "history depth (default: 5 for raw sensors, 10 for the rest)", .min = 1, .max = 10000},
    {.key = "history", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "keep_last (overwrite, ROS 2's default) or keep_all (wait up to max_blocking_ms, then drop and count)",
     .choices = "keep_last|keep_all"},
};

#define INSD_DDS_QOS_TOPIC(NAME)                                                                   \
  {.key = NAME, .type = OptionType::kTable, .default_toml = "", .meaning = "QoS of this topic",   \
   .children = kQosTopicOptions, .n_children = std::size(kQosTopicOptions)}
inline constexpr OptionSpec kQosOptions[] = {
    INSD_DDS_QOS_TOPIC("imu"),         INSD_DDS_QOS_TOPIC("mag"),       INSD_DDS_QOS_TOPIC("navsat"),
    INSD_DDS_QOS_TOPIC("odom"),        INSD_DDS_QOS_TOPIC("diagnostics"), INSD_DDS_QOS_TOPIC("nav_state"),
    INSD_DDS_QOS_TOPIC("insd_diagnostics"),
};
#undef INSD_DDS_QOS_TOPIC

// [sink.security]: present = DDS Security on. File names are relative to `dir`.
inline constexpr OptionSpec kSecurityOptions[] = {
    {.key = "enabled", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "DDS Security on (false keeps the table but publishes without it)"},
    {.key = "dir", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "folder of the files below (relative to the config file; \"\" = the config file's folder)"},
    {.key = "identity", .type = OptionType::kString, .default_toml = "\"insd\"",
     .meaning = "this node's name in the default file names <identity>_cert.pem, _key.pem, _permissions.p7s"},
    {.key = "identity_ca", .type = OptionType::kString, .default_toml = "\"identity_ca.pem\"",
     .meaning = "PEM certificate of the CA that signs every node's identity"},
    {.key = "certificate", .type = OptionType::kString, .default_toml = "",
     .meaning = "PEM identity certificate of this node (default <identity>_cert.pem)"},
    {.key = "private_key", .type = OptionType::kString, .default_toml = "",
     .meaning = "PEM private key of this node, not readable by others (default <identity>_key.pem)"},
    {.key = "permissions_ca", .type = OptionType::kString, .default_toml = "\"permissions_ca.pem\"",
     .meaning = "PEM certificate of the CA that signs governance and permissions"},
    {.key = "governance", .type = OptionType::kString, .default_toml = "\"governance.p7s\"",
     .meaning = "S/MIME-signed governance document (domain rules)"},
    {.key = "permissions", .type = OptionType::kString, .default_toml = "",
     .meaning = "S/MIME-signed permissions of this node (default <identity>_permissions.p7s)"},
    {.key = "plugin_dir", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "folder of libdds_security_{auth,ac,crypto}.so (\"\" = beside libddsc)"},
};

inline constexpr OptionSpec kSinkOptions[] = {
    {.key = "domain", .type = OptionType::kInteger, .default_toml = "0", .meaning = "DDS domain id",
     .min = 0, .max = 232},
    {.key = "namespace", .type = OptionType::kString, .default_toml = "\"insd\"",
     .meaning = "ROS 2 namespace: topics are /<namespace>/<topic> (DDS rt/<namespace>/<topic>)"},
    {.key = "topics", .type = OptionType::kStringArray,
     .default_toml = "[\"imu\", \"mag\", \"navsat\", \"odom\", \"diagnostics\", \"nav_state\", \"insd_diagnostics\"]",
     .meaning = "topics to publish: imu mag navsat odom diagnostics nav_state insd_diagnostics"},
    {.key = "qos", .type = OptionType::kTable, .default_toml = "",
     .meaning = "per-topic QoS, e.g. qos.imu = { reliability = \"reliable\", depth = 20 }",
     .children = kQosOptions, .n_children = std::size(kQosOptions)},
    {.key = "max_blocking_ms", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "longest a reliable write may wait for a slow subscriber before the sample is dropped",
     .min = 0.0, .max = 1000.0},
    {.key = "cyclone_config", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "Cyclone DDS XML file (relative to the config file); \"\" = Cyclone's default / CYCLONEDDS_URI"},
    {.key = "security", .type = OptionType::kTable, .default_toml = "",
     .meaning = "DDS Security (authentication, access control, encryption): see deploy/dds-security/README.md",
     .children = kSecurityOptions, .n_children = std::size(kSecurityOptions)},
    {.key = "frame_id", .type = OptionType::kString, .default_toml = "\"base_link\"",
     .meaning = "frame id of the body (FLU) in the ROS messages"},
    {.key = "world_frame_id", .type = OptionType::kString, .default_toml = "\"odom\"",
     .meaning = "frame id of the world (ENU at the navigation origin) in nav_msgs/Odometry"},
    {.key = "gnss_uere_m", .type = OptionType::kFloat, .default_toml = "4.0",
     .meaning = "1-sigma range error that turns HDOP/VDOP into NavSatFix's approximated covariance",
     .min = 0.01, .max = 100.0},
};

}  // namespace insd::dds
