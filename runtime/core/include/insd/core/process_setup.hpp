// What the service needs of the whole process, done once by the program that owns the process
// (insd's main), never by a library class that a tool may embed: the default stack of threads
// that libraries start (Cyclone DDS's), and, with [runtime] lock_memory, one malloc arena and
// mlockall. Called after Service::build() (every allocation the build makes exists by then, so
// mlockall fails whole, softly, when RLIMIT_MEMLOCK cannot hold it) and before Service::start()
// (every thread of the pipeline is started under it).
#pragma once

#include <string>

#include "insd/config/service_config.hpp"

namespace insd::core {

struct ProcessSetup {
  bool memory_locked = false;
  std::string warning;  // what was asked for and not obtained ("" when all was)
};

ProcessSetup set_up_process(const config::RuntimeConfig& runtime);

}  // namespace insd::core
