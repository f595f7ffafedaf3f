# insd_nmea: NMEA-0183 framing, parsing and fix assembly. Depends only on the standard library and
# interfaces/insd/records.hpp, so tests/nmea can also build it with clang alone for the fuzzer.
set(INSD_NMEA_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/reject.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sentence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fields.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/messages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fix_assembler.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mtk.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/line_framer.cpp
  CACHE INTERNAL "sources of insd_nmea (the fuzzer in tests/nmea compiles them again with clang)")
insd_add_library(insd_nmea SOURCES ${INSD_NMEA_SOURCES})
