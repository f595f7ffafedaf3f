// insd-echo --stats: per topic, the reception rate, the latency from the writer's publication
// timestamp to reception, the age of the sample's own stamp (acquisition -> reception, when the
// stamp is CLOCK_REALTIME-based on the same machine or GNSS-synchronised) and the gaps in stamps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace insd::echo {

struct Percentiles {
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

class TopicStats {
 public:
  void add(std::int64_t publication_ns, std::int64_t stamp_ns, std::int64_t received_ns);
  std::uint64_t received() const { return latency_ns_.size(); }
  double rate_hz() const;
  Percentiles latency() const { return percentiles(latency_ns_); }
  Percentiles stamp_age() const { return percentiles(age_ns_); }
  // Stamp intervals longer than 1.5x the median interval: lost or late samples.
  std::uint64_t gaps() const;
  double max_interval_ms() const;
  bool stamps_increasing() const { return !stamp_went_back_; }

 private:
  static Percentiles percentiles(std::vector<std::int64_t> v);
  std::vector<std::int64_t> latency_ns_, age_ns_, interval_ns_;
  std::int64_t first_rx_ns_ = 0, last_rx_ns_ = 0, last_stamp_ns_ = 0;
  bool stamp_went_back_ = false;
};

}  // namespace insd::echo
