#include "insd/core/sink_slot.hpp"

namespace insd::core {
namespace {

// The member of `kind` alone, between an OutputRecord and a SinkSlot (either way round: both
// have the same member names for every kind a slot carries).
template <class To, class From>
void copy_payload(RecordKind kind, To& to, const From& from) {
  switch (kind) {
    case RecordKind::kImu: to.imu = from.imu; break;
    case RecordKind::kMag: to.mag = from.mag; break;
    case RecordKind::kGnss: to.gnss = from.gnss; break;
    case RecordKind::kTruth: to.truth = from.truth; break;
    case RecordKind::kNav: to.nav = from.nav; break;
    case RecordKind::kBaro: to.baro = from.baro; break;
    case RecordKind::kDiagnostics:  // in SinkChannel::diag_ring
    case RecordKind::kCount: break;
  }
}

}  // namespace

std::size_t payload_bytes(RecordKind kind) {
  switch (kind) {
    case RecordKind::kImu: return sizeof(RecordKind) + sizeof(ImuSample);
    case RecordKind::kMag: return sizeof(RecordKind) + sizeof(MagSample);
    case RecordKind::kGnss: return sizeof(RecordKind) + sizeof(GnssFix);
    case RecordKind::kTruth: return sizeof(RecordKind) + sizeof(Truth);
    case RecordKind::kNav: return sizeof(RecordKind) + sizeof(NavState);
    case RecordKind::kBaro: return sizeof(RecordKind) + sizeof(BaroSample);
    case RecordKind::kDiagnostics: return sizeof(RecordKind) + sizeof(Diagnostics);
    case RecordKind::kCount: break;
  }
  return sizeof(RecordKind);
}

void pack(const OutputRecord& r, SinkSlot& slot) {
  slot.kind = r.kind;
  copy_payload(r.kind, slot, r);
}

void unpack(const SinkSlot& slot, OutputRecord& out) {
  out.kind = slot.kind;
  copy_payload(slot.kind, out, slot);
}

}  // namespace insd::core
