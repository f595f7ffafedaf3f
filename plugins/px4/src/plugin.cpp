// Registers the px4_dds sink with the runtime's loader.
#include "insd/px4/px4_options.hpp"
#include "insd/px4/px4_sink.hpp"

INSD_REGISTER_PLUGIN(kSink, insd::px4::Px4Sink, "px4_dds", "1.0",
                     "publishes the estimate as PX4's VehicleOdometry (fmu/in/vehicle_visual_odometry) and "
                     "AuxGlobalPosition for PX4's uXRCE-DDS agent",
                     insd::px4::kPx4Options)
