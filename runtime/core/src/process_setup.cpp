#include "insd/core/process_setup.hpp"

#include "insd/core/realtime.hpp"
#include "insd/core/thread.hpp"

namespace insd::core {

ProcessSetup set_up_process(const config::RuntimeConfig& runtime) {
  ProcessSetup out;
  if (runtime.lock_memory) out.memory_locked = lock_all_memory(out.warning);
  // Threads of libraries (Cyclone DDS's, started by a sink) get a bounded stack too.
  use_bounded_default_stacks(kLibraryStackBytes);
  return out;
}

}  // namespace insd::core
