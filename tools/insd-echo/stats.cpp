#include "stats.hpp"

#include <algorithm>

namespace insd::echo {

void TopicStats::add(std::int64_t publication_ns, std::int64_t stamp_ns, std::int64_t received_ns) {
  if (latency_ns_.empty()) first_rx_ns_ = received_ns;
  last_rx_ns_ = received_ns;
  latency_ns_.push_back(received_ns - publication_ns);
  age_ns_.push_back(received_ns - stamp_ns);
  if (last_stamp_ns_ != 0) {
    if (stamp_ns <= last_stamp_ns_) stamp_went_back_ = true;
    interval_ns_.push_back(stamp_ns - last_stamp_ns_);
  }
  last_stamp_ns_ = stamp_ns;
}

double TopicStats::rate_hz() const {
  if (latency_ns_.size() < 2 || last_rx_ns_ <= first_rx_ns_) return 0.0;
  return static_cast<double>(latency_ns_.size() - 1) * 1e9 / static_cast<double>(last_rx_ns_ - first_rx_ns_);
}

std::uint64_t TopicStats::gaps() const {
  if (interval_ns_.size() < 3) return 0;
  std::vector<std::int64_t> sorted = interval_ns_;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const std::int64_t median = sorted[sorted.size() / 2];
  return static_cast<std::uint64_t>(
      std::count_if(interval_ns_.begin(), interval_ns_.end(), [median](std::int64_t i) { return 2 * i > 3 * median; }));
}

double TopicStats::max_interval_ms() const {
  if (interval_ns_.empty()) return 0.0;
  return static_cast<double>(*std::max_element(interval_ns_.begin(), interval_ns_.end())) * 1e-6;
}

Percentiles TopicStats::percentiles(std::vector<std::int64_t> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  auto at = [&v](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return static_cast<double>(v[std::min(i, v.size() - 1)]) * 1e-6;
  };
  return {at(0.50), at(0.99), static_cast<double>(v.back()) * 1e-6};
}

}  // namespace insd::echo
