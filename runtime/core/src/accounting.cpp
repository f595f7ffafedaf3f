#include "insd/core/accounting.hpp"

#include <algorithm>
#include <cstring>

namespace insd::core {
namespace {

void set_name(StreamStats& st, const std::string& name) {
  const std::size_t n = std::min<std::size_t>(name.size(), kStreamNameLen - 1);
  std::memcpy(st.name, name.data(), n);
  st.name[n] = '\0';
}

}  // namespace

StreamStats final_counts(const SourceChannel& source) {
  StreamStats st;
  set_name(st, source.name());
  st.records_in = source.offered.load(std::memory_order_acquire);
  st.consumed = source.ring.popped();
  st.dropped = source.ring.dropped();
  st.rejected = source.rejected.load(std::memory_order_acquire);
  st.time_rejected = source.time_rejected.load(std::memory_order_acquire);
  st.malformed = source.malformed.load(std::memory_order_acquire);
  if (source.finished.load(std::memory_order_acquire)) st.flags |= kStreamFinished;
  if (source.failed.load(std::memory_order_acquire)) st.flags |= kStreamFailed;
  if (!balanced(st)) st.flags |= kStreamUnbalanced;
  return st;
}

StreamStats final_counts(const SinkChannel& sink) {
  StreamStats st;
  set_name(st, sink.name);
  st.records_in = sink.offered.load(std::memory_order_acquire);
  const std::uint64_t abandoned = sink.abandoned.load(std::memory_order_acquire);
  // An abandoned sink's thread may still be taking records: count only what it had taken when
  // it was given up, the rest of what was pushed is the abandoned part.
  st.consumed = abandoned > 0 ? sink.ring.pushed() - abandoned : sink.ring.popped();
  st.dropped = sink.dropped() + abandoned;
  if (sink.finished.load(std::memory_order_acquire)) st.flags |= kStreamFinished;
  if (sink.failed.load(std::memory_order_acquire)) st.flags |= kStreamFailed;
  if (abandoned > 0) st.flags |= kStreamStale;
  if (!balanced(st)) st.flags |= kStreamUnbalanced;
  return st;
}

bool balanced(const StreamStats& s) { return s.records_in == s.consumed + s.dropped + s.rejected; }

std::string accounting_error(const char* kind, const StreamStats& s) {
  if (balanced(s)) return {};
  const std::uint64_t out = s.consumed + s.dropped + s.rejected;
  return std::string(kind) + " '" + s.name + "': " + std::to_string(s.records_in) + " record(s) in, but " +
         std::to_string(s.consumed) + " consumed + " + std::to_string(s.dropped) + " dropped + " +
         std::to_string(s.rejected) + " rejected = " + std::to_string(out);
}

}  // namespace insd::core
