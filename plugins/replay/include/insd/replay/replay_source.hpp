// The "replay" source: plays an ASL data-set folder (replay_data.hpp) into the runtime.
//
// Two modes:
//   - speed = "max": as_fast_as_possible() is true, so the runtime runs in lockstep on the data's
//     clock; records keep the data set's own timestamps and push() waits for ring space. Two runs
//     push the same records in the same order: the output is bit-identical.
//   - speed = k: each record is released when CLOCK_MONOTONIC reaches
//     start + (t_data - t_first) / k (clock_nanosleep TIMER_ABSTIME, so sleeps never accumulate
//     drift) and is stamped t_data + (start - t_first), i.e. with CLOCK_MONOTONIC at k = 1. The
//     stamps keep the data's spacing at any k, so an estimator integrates correctly. To score such
//     a run, the recording's times are taken back to the data set's clock by the constant offset
//     (start - t_first): insd-eval finds it by looking up the recording's first raw IMU sample among
//     the data set's samples (eval::imu_time_offset), so start_s and the start time need not be known.
// The source finishes (run() returns ok) when the data set is exhausted.
#pragma once

#include "insd/asl/dataset_info.hpp"
#include "insd/plugin.hpp"
#include "insd/replay/replay_options.hpp"

namespace insd::replay {

class ReplaySource final : public Source {
 public:
  Status configure(const PluginConfig& config) override;
  bool as_fast_as_possible() const override { return options_.max_speed(); }
  SiteInfo site_info() const override { return site_; }
  Status run(SourceContext& ctx) override;

  const asl::DatasetInfo& dataset() const { return info_; }

 private:
  Status run_checked(SourceContext& ctx);

  ReplayOptions options_;
  asl::DatasetInfo info_;
  SiteInfo site_;
  std::string instance_;
};

}  // namespace insd::replay
