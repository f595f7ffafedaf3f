// Registers the ardupilot_dds sink with the runtime's loader.
#include "insd/ardupilot/ardupilot_sink.hpp"
#include "insd/options.hpp"

namespace {
constexpr insd::OptionSpec kOptions[] = {
    {.key = "domain", .type = insd::OptionType::kInteger, .default_toml = "0",
     .meaning = "DDS domain id: the micro-ROS agent's (ArduPilot's DDS_DOMAIN_ID)", .min = 0, .max = 232},
    {.key = "rate_hz", .type = insd::OptionType::kFloat, .default_toml = "30.0",
     .meaning = "publication rate of the odom -> base_link transform", .min = 1.0, .max = 1000.0},
    {.key = "cyclone_config", .type = insd::OptionType::kString, .default_toml = "\"\"",
     .meaning = "Cyclone DDS XML (relative to the config file); \"\" = Cyclone's default"},
};
}  // namespace

INSD_REGISTER_PLUGIN(kSink, insd::ardupilot::ArduPilotSink, "ardupilot_dds", "1.0",
                     "publishes the estimate as the odom -> base_link transform ArduPilot reads on rt/ap/tf",
                     kOptions)
