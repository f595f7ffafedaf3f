// What the DDS sink did with the records it consumed. Touched only on the sink thread.
#pragma once

#include <array>
#include <cstdint>

#include "insd/dds/topics.hpp"

namespace insd::dds {

struct PublisherCounts {
  std::uint64_t written = 0;         // dds_write() accepted the sample
  std::uint64_t write_failures = 0;  // dds_write() failed or timed out: that sample is dropped
  std::uint64_t unconverted = 0;     // record not expressible (non-finite data): dropped
  std::array<std::uint64_t, kTopicCount> written_by_topic{};
  std::array<std::uint64_t, kTopicCount> failures_by_topic{};
  std::int64_t longest_write_ns = 0;  // slowest dds_write(): shows a subscriber holding us back
};

}  // namespace insd::dds
