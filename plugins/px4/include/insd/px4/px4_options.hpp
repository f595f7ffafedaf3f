// The px4_dds sink's declared options: what the runtime validates and --describe prints.
#pragma once

#include "insd/options.hpp"

namespace insd::px4 {

inline constexpr OptionSpec kPx4Options[] = {
    {.key = "domain", .type = OptionType::kInteger, .default_toml = "0",
     .meaning = "DDS domain id: the agent's (PX4 UXRCE_DDS_DOM_ID, default 0)", .min = 0, .max = 232},
    {.key = "namespace", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "PX4 client namespace (UXRCE_DDS_NS_IDX / uxrce_dds_client -n): topics rt/<namespace>/fmu/in/...; \"\" = rt/fmu/in/..."},
    {.key = "topics", .type = OptionType::kStringArray,
     .default_toml = "[\"vehicle_visual_odometry\", \"aux_global_position\"]",
     .meaning = "PX4 topics to publish: vehicle_visual_odometry aux_global_position"},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "50.0",
     .meaning = "publication rate (at most the estimator's; EKF2 drops external vision older than 200 ms)",
     .min = 1.0, .max = 1000.0},
    {.key = "agp_id", .type = OptionType::kInteger, .default_toml = "1",
     .meaning = "AuxGlobalPosition.id: set EKF2_AGP0_ID to the same value", .min = 1, .max = 255},
    {.key = "cyclone_config", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "Cyclone DDS XML (relative to the config file): the discovery the agent's UXRCE_DDS_PTCFG needs; \"\" = Cyclone's default"},
};

}  // namespace insd::px4
