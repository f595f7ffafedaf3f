#include "insd/calibration/static_detector.hpp"

namespace insd::calibration {

std::vector<StaticSegment> find_static_segments(std::span<const ImuSample> samples,
                                                const StaticDetectorOptions& options) {
  std::vector<StaticSegment> out;
  const auto window_ns = static_cast<std::int64_t>(options.window_s * 1e9);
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

  std::size_t i = 0;
  while (i < samples.size()) {
    std::size_t j = i;
    while (j < samples.size() && samples[j].t_ns - samples[i].t_ns < window_ns) ++j;
    const auto window = samples.subspan(i, j - i);
    const ImuStats s = imu_stats(window);
    const bool still = s.n >= 3 && s.at_rest(options.limits);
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
