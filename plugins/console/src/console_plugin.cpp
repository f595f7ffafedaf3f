// Registers the console sink (writing to stdout) with the runtime's plugin loader.
#include "insd/console/console_sink.hpp"

INSD_REGISTER_PLUGIN(kSink, insd::console::ConsoleSink, "console", "1.0",
                     "status line per second and an attitude/heading RMS summary against truth",
                     insd::console::kConsoleOptions)
