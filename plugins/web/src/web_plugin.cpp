// Registers the web sink (Foxglove WebSocket + dashboard) with the runtime's plugin loader.
#include "insd/web/web_sink.hpp"

INSD_REGISTER_PLUGIN(kSink, insd::web::WebSink, "web", "1.0",
                     "Foxglove WebSocket (foxglove.websocket.v1) and the live dashboard on one HTTP port",
                     insd::web::kWebOptions)
