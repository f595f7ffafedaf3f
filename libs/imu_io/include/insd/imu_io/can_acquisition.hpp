// The imu_can source thread's loop: frames from a CanFrameSource through the MbedFrameAssembler
// into the SourceContext. Bad frames and log lines are counted as malformed; bus-state changes,
// a silent mbed and a downed interface are logged when they happen (this is the source's thread,
// not the estimator's), the counters every stats_interval_s.
#pragma once

#include "insd/imu_io/can_config.hpp"
#include "insd/imu_io/can_frame_source.hpp"
#include "insd/imu_io/mbed_assembler.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {

// Returns ok when stopped or when the source ends (replay exhausted, peer closed).
Status run_can_acquisition(SourceContext& ctx, CanFrameSource& source, MbedFrameAssembler& assembler,
                           const CanSourceConfig& config);

}  // namespace insd::imu_io
