// Registers the sim source with the runtime's plugin loader.
#include "insd/sim/sim_options.hpp"
#include "insd/sim/sim_source.hpp"

INSD_REGISTER_PLUGIN(kSource, insd::sim::SimSource, "sim", "1.0",
                     "simulated six-wheeled ground robot (the seed's platform) or multirotor, "
                     "with IMU, magnetometer, GPS and truth",
                     insd::sim::kSimOptions)
