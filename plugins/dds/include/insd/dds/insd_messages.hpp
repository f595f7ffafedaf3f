// insd records -> insd::msg types (interfaces/dds/insd_msgs.idl): a field-for-field copy in
// insd's own frames, plus the stamp (monotonic validity time, UTC and where UTC came from).
#pragma once

#include <array>

#include "insd/dds/publisher_counts.hpp"
#include "insd/dds/utc_clock.hpp"
#include "insd/records.hpp"
#include "insd_msgs.h"

namespace insd::dds {

// nav.utc_ns wins when the estimator set it; `fallback` otherwise.
void fill_nav_state(const NavState& nav, const Utc& fallback, insd_msg_NavState& out);

// The stream sequences point into `storage`, which must outlive the write.
struct DiagnosticsStorage {
  std::array<insd_msg_StreamStats, kMaxStreams> sources{};
  std::array<insd_msg_StreamStats, kMaxStreams> sinks{};
};
void fill_insd_diagnostics(const Diagnostics& d, const Utc& stamp, const PublisherCounts& pub,
                           DiagnosticsStorage& storage, insd_msg_Diagnostics& out);

}  // namespace insd::dds
