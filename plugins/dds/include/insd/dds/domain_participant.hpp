// One DDS participant on a domain that a Cyclone XML may configure: what every insd sink that
// publishes on DDS (dds, px4_dds) opens at start and deletes at stop.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <dds/dds.h>

#include "insd/plugin.hpp"

namespace insd::dds {

struct DomainParticipant {
  dds_entity_t domain = 0;       // only when this sink created the domain (from cyclone_config)
  dds_entity_t participant = 0;  // > 0 once open
};

// A `cyclone_config` option made absolute: relative to the directory of the config file
// `config_path` (or the working directory when there is none); "" stays "". The error names `who`.
Status resolve_cyclone_config(const std::string& value, std::string_view config_path, std::string_view who,
                              std::string& absolute);

// Creates domain `id` from `cyclone_config` (an absolute path; "" = Cyclone's default or
// CYCLONEDDS_URI) and a participant on it with `qos` (may be nullptr). When another part of this
// process made the domain first, its configuration stands and a warning names `who`. On failure
// nothing stays open; the error starts with `who` and, for the participant, says
// `participant_hint` after the return code's name.
Status open_participant(int id, const std::string& cyclone_config, const dds_qos_t* qos, std::string_view who,
                        DomainParticipant& out, std::string_view participant_hint = "");

// Deletes the domain (when ours) or the participant, and every entity below it.
void close_participant(DomainParticipant& p);

// A topic named `name` of the keyless type `descriptor` and its writer, both with `qos`; the writer
// holds the topic's one instance for its lifetime. Returns the writer, or Cyclone's negative return
// code. Why the hold: a write that leaves no reader or history holding the instance drops Cyclone's
// last reference to it, and each drop queues a request (an allocation) to Cyclone's garbage
// collector thread, which runs SCHED_OTHER like the sinks: starved beside other services (under
// AddressSanitizer beside two builds) its queue grew by some 6 MB in 5 s. Held, a write reuses it.
dds_entity_t create_keyless_writer(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                                   const char* name, const dds_qos_t* qos);

// Readers a writer is matched with now (0 for no writer).
std::uint32_t matched_readers(dds_entity_t writer);

}  // namespace insd::dds
