// Accounting of the rings: every record offered to a ring is consumed, dropped (ring full, or
// left behind in a sink abandoned at shutdown) or rejected (refused by the runtime's checks):
//
//     records_in = consumed + dropped + rejected
//
// Checked on every run's final counts, once every thread has stopped; a ring for which it does
// not hold is a bug (a record lost without a count), flagged kStreamUnbalanced and logged.
#pragma once

#include <string>

#include "insd/core/channels.hpp"
#include "insd/records.hpp"

namespace insd::core {

// The final counts of a ring whose producer and consumer have stopped.
StreamStats final_counts(const SourceChannel& source);
StreamStats final_counts(const SinkChannel& sink);

bool balanced(const StreamStats& s);
// "" when balanced, else what does not add up, naming the ring.
std::string accounting_error(const char* kind, const StreamStats& s);

}  // namespace insd::core
