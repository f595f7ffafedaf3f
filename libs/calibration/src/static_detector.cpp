#include "insd/calibration/static_detector.hpp"

#include "insd/navmath/rotation.hpp"

namespace insd::calibration {

std::vector<StaticSegment> find_static_segments(std::span<const ImuSample> samples,
                                                const StaticDetectorOptions& options) {
  std::vector<StaticSegment> out;
  const auto window_ns = static_cast<std::int64_t>(options.rest.window_s * 1e9);
  const auto min_ns = static_cast<std::int64_t>(options.min_duration_s * 1e9);
  std::size_t run_begin = 0, run_end = 0;  // [begin, end) of the current still run
  bool in_run = false;

  auto close_run = [&] {
    if (!in_run) return;
    in_run = false;
    const auto seg = samples.subspan(run_begin, run_end - run_begin);
    if (seg.empty() || seg.back().t_ns - seg.front().t_ns < min_ns) return;
    out.push_back({seg.front().t_ns, seg.back().t_ns, imu_stats(seg)});
  };

  // Blocks are cut at the samples' own timestamps; the detector tests each one as it closes.
  navmath::RestDetector detector(options.rest);
  std::size_t i = 0;
  while (i < samples.size()) {
    std::size_t j = i;
    for (; j < samples.size() && (j == i || samples[j].t_ns - samples[i].t_ns < window_ns); ++j) {
      detector.update(navmath::to_eigen(samples[j].gyro_rad_s), navmath::to_eigen(samples[j].accel_m_s2),
                      0.0);  // a block's duration comes with close_block
    }
    const double block_s = static_cast<double>(samples[j - 1].t_ns - samples[i].t_ns) * 1e-9;
    const bool still = detector.close_block(block_s);
    if (still) {
      if (!in_run) run_begin = i, in_run = true;
      run_end = j;
    } else {
      close_run();
    }
    i = j;
  }
  close_run();
  return out;
}

}  // namespace insd::calibration
