// Prints each insd topic's sample through an Emitter, field names as in the .msg / .idl files,
// and reads the sample's stamp (UTC) for the statistics.
#pragma once

#include <cstdint>

#include "emitter.hpp"
#include "insd/dds/topics.hpp"

namespace insd::echo {

void print_sample(dds::TopicId id, const void* sample, Emitter& e);
// The sample's UTC stamp in ns since the epoch (header.stamp or insd's stamp.utc_ns).
std::int64_t sample_stamp_ns(dds::TopicId id, const void* sample);

}  // namespace insd::echo
