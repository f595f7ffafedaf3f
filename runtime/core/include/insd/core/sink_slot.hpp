// What a sink's ring carries, and how an OutputRecord goes in and comes out of it.
//
// OutputRecord (interfaces/insd/records.hpp, what Sink::consume receives) is a union sized by its
// largest member, Diagnostics (about 2.1 KB). A ring of OutputRecords copied 2.1 KB for every
// 64-byte IMU sample and held 2.1 KB a slot (8.8 MB for the default 4096 slots, all of it locked
// by mlockall). A SinkSlot is sized by the largest record that flows every cycle, NavState, and a
// push or pop copies only the bytes of the record's own kind. Diagnostics (once a diagnostics
// period) travel beside it: the slot carries the kind alone, in its place in the order, and the
// Diagnostics itself waits in a small ring of its own (SinkChannel::diag_ring).
#pragma once

#include <cstddef>
#include <type_traits>

#include "insd/records.hpp"

namespace insd::core {

struct SinkSlot {
  RecordKind kind = RecordKind::kNav;
  union {
    ImuSample imu;
    MagSample mag;
    GnssFix gnss;
    Truth truth;
    NavState nav;
    BaroSample baro;
  };
  SinkSlot() : nav{} {}
};

static_assert(std::is_trivially_copyable_v<SinkSlot>);
// A new record kind must be given a place here (pack/unpack/payload_bytes), or a path beside
// the slot like Diagnostics: this fails to compile until then.
static_assert(static_cast<int>(RecordKind::kCount) == 7, "a record kind was added: carry it in SinkSlot");
static_assert(sizeof(SinkSlot) <= sizeof(NavState) + alignof(NavState), "a slot is sized by NavState");

// The bytes of a record of `kind` that cross a ring: its payload (Diagnostics: its own ring's
// copy), plus the kind.
std::size_t payload_bytes(RecordKind kind);

// Copies r's kind and the payload of that kind alone (nothing for Diagnostics) into the slot.
void pack(const OutputRecord& r, SinkSlot& slot);
// The reverse: the kind and its payload into `out` (other members of out are left as they were).
void unpack(const SinkSlot& slot, OutputRecord& out);

}  // namespace insd::core
