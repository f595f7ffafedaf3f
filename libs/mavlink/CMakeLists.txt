# A small MAVLink 2 encoder written from the message definitions (mavlink/mavlink,
# message_definitions/v1.0/minimal.xml and common.xml): no Debian package carries MAVLink.
insd_add_library(insd_mavlink SOURCES src/frame.cpp)
