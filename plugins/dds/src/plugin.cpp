// Registers the dds sink with the runtime's loader.
#include "insd/dds/dds_sink.hpp"
#include "insd/dds/sink_options.hpp"

INSD_REGISTER_PLUGIN(kSink, insd::dds::DdsSink, "dds", "1.0",
                     "publishes the estimate and raw sensors on Cyclone DDS as ROS 2 messages and insd::msg types",
                     insd::dds::kSinkOptions)
