insd_add_test(test_nmea
  SOURCES vectors_test.cpp gpsd_captures_test.cpp framer_test.cpp nav_datasets_test.cpp assembler_test.cpp mtk_test.cpp
  LIBS insd_nmea
  LABELS nmea TIMEOUT 120)

# insd-nmea run as a program.
insd_add_test(test_insd_nmea_tool SOURCES tool_test.cpp LABELS nmea TIMEOUT 60)
if(TARGET insd-nmea AND TARGET test_insd_nmea_tool)
  add_dependencies(test_insd_nmea_tool insd-nmea)
endif()

# The serial path for real: the gps_nmea plugin (loaded from its .so) reading a pseudo-terminal.
insd_add_test(test_gps_nmea_pty
  SOURCES gps_nmea_pty_test.cpp
  LIBS insd_nmea spdlog::spdlog util dl
  LABELS nmea TIMEOUT 120)
if(TARGET insd_plugin_gps_nmea AND TARGET test_gps_nmea_pty)
  add_dependencies(test_gps_nmea_pty insd_plugin_gps_nmea)
endif()

# libFuzzer target for the framer + parser, built with clang++ directly (the library needs only
# the standard library and interfaces/insd/records.hpp), seeded from the real files in the shared
# nmea/ folder. ctest runs a bounded smoke run; for a real campaign run it by hand, e.g.
#   mkdir -p /tmp/nmea-corpus && build-<you>/bin/fuzz_nmea -max_total_time=3600 -jobs=2 \
#     -max_len=4096 /tmp/nmea-corpus /work/shared/data/nmea
# (new inputs are written to the first corpus folder only; the shared data stays read-only).
if(NOT INSD_CONCURRENCY_ONLY)
  find_program(INSD_CLANGXX NAMES clang++ clang++-18 clang++-17 clang++-16 clang++-15 clang++-14)
  set(fuzz_bin ${CMAKE_BINARY_DIR}/bin/fuzz_nmea)
  set(fuzz_corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
  if(INSD_CLANGXX)
    file(GLOB nmea_headers ${CMAKE_SOURCE_DIR}/libs/nmea/include/insd/nmea/*.hpp)
    add_custom_command(OUTPUT ${fuzz_bin}
      COMMAND ${INSD_CLANGXX} -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined
              -fno-sanitize-recover=undefined
              -I${CMAKE_SOURCE_DIR}/libs/nmea/include -I${CMAKE_SOURCE_DIR}/interfaces
              ${INSD_NMEA_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_nmea.cpp -o ${fuzz_bin}
      DEPENDS ${INSD_NMEA_SOURCES} ${nmea_headers} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_nmea.cpp
      COMMENT "libFuzzer target fuzz_nmea (clang++)" VERBATIM)
    add_custom_target(fuzz_nmea ALL DEPENDS ${fuzz_bin})
    file(MAKE_DIRECTORY ${fuzz_corpus})
    add_test(NAME fuzz_nmea COMMAND ${fuzz_bin} -runs=20000 -max_total_time=60 -max_len=4096
             ${fuzz_corpus} ${INSD_SHARED_DATA_DIR}/nmea)
  else()
    add_test(NAME fuzz_nmea COMMAND sh -c
             "echo 'fuzz_nmea: clang++ not found: install clang (libFuzzer) to build and run the NMEA fuzzer' >&2; exit 1")
  endif()
  set_tests_properties(fuzz_nmea PROPERTIES TIMEOUT 120 LABELS "nmea;fuzz")
endif()

insd_add_bench(bench_nmea SOURCES bench_nmea.cpp LIBS insd_nmea)
