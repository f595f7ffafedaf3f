// Records raw sensor data from a configured live source (any source plugin: imu_i2c, imu_can,
// replay, sim) by running insd's own runtime with no estimator and one in-code sink.
//
// Raw means raw: the runtime applies a source's [source.calibration] and `mounting` to every
// record, but a calibration must be measured in the chip's own axes on uncorrected data, so the
// selected source's calibration is reset to identity and its mounting to zero before the service
// is built, and every other source and sink of the file is left out.
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "insd/records.hpp"

namespace insd::calibrate {

struct Recording {
  std::vector<ImuSample> imu;
  std::vector<MagSample> mag;
  std::vector<Truth> truth;  // from sources that know it (the simulator): lets tests score
};

struct LiveOptions {
  std::string config_path;
  std::size_t source_index = 0;
  double duration_s = 60.0;  // wall time (a lockstep source stops at the end of its data)
  // Called about once a second on a helper thread with the data so far (under the recorder's
  // lock); returning true stops the recording early (e.g. all six positions seen).
  std::function<bool(const Recording&)> on_progress;
};

// Returns false with `error` set when the config cannot be loaded or the service not started.
bool record_live(const LiveOptions& options, Recording& out, std::string& error);

}  // namespace insd::calibrate
