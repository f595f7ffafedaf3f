// Registers the recorder sink with the runtime's plugin loader.
#include "insd/recorder/recorder_sink.hpp"

INSD_REGISTER_PLUGIN(kSink, insd::recorder::RecorderSink, "recorder", "1.0",
                     "records navigation output, diagnostics and the raw sensor streams as an ASL data set",
                     insd::recorder::kRecorderOptions)
