// Registers the replay source with the runtime's plugin loader.
#include "insd/replay/replay_options.hpp"
#include "insd/replay/replay_source.hpp"

INSD_REGISTER_PLUGIN(kSource, insd::replay::ReplaySource, "replay", "1.0",
                     "replays an ASL data-set folder (imu0, mag0, gnss0/nmea.log, ground truth) in real "
                     "time or as fast as possible (deterministic lockstep)",
                     insd::replay::kReplayOptions)
