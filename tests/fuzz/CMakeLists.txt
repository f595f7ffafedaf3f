# Fuzz targets for every parser that reads outside data (issue #11, "Bad input, fuzzed").
#
# One source per target, fuzz_<name>.cpp, defines LLVMFuzzerTestOneInput. It is built twice:
#   - always, with the project's compiler (GCC in make test), linked to fuzz_driver.cpp: a plain
#     main that runs every file of the corpora once. ctest runs it as fuzz_<name>_corpus, so the
#     hand-written edge cases, the regression inputs of fixed bugs and the heads of the real data
#     replay under GCC's ASan+UBSan too;
#   - when clang++ is there, in a nested clang build (build/.../fuzz-clang, only the libraries the
#     targets need) with -fsanitize=fuzzer,address,undefined. ctest runs each for a bounded time
#     as fuzz_<name>: a crash, a hang (-timeout), a sanitizer report or unbounded memory
#     (-rss_limit_mb) fails it. README.md here says how to run them longer.
# The corpora: corpus/<name>/ (committed, small) plus data-corpus/<name>/, cut at test time from
# the real files in INSD_SHARED_DATA_DIR (data_corpus.cmake) so no large data is committed.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

set(INSD_FUZZ_TARGETS nmea nmea_log asl_csv dataset config candump can_frames state_file)
set(fuzz_libs_nmea insd_nmea)
set(fuzz_libs_nmea_log insd_asl insd_nmea)
set(fuzz_libs_asl_csv insd_asl)
set(fuzz_libs_dataset insd_asl)
set(fuzz_libs_config insd_config insd_imu_io)
set(fuzz_libs_candump insd_imu_io)
set(fuzz_libs_can_frames insd_imu_io)
set(fuzz_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_plugins)

# The option-table stand-ins the config target loads (stub_plugin.cpp), in a folder of their own
# so nothing else ever finds them: 1 sim, 2 replay, 3 imu_can, 4 imu_i2c, 5 ekf, 6 complementary,
# 7 console, 8 recorder, 9 dds.
set(stub_names sim replay imu_can imu_i2c ekf complementary console recorder dds)
set(stub_targets)
set(stub_index 1)
foreach(stub ${stub_names})
  add_library(fuzz_stub_${stub} MODULE stub_plugin.cpp)
  insd_target_defaults(fuzz_stub_${stub})
  target_compile_definitions(fuzz_stub_${stub} PRIVATE INSD_STUB=${stub_index})
  target_include_directories(fuzz_stub_${stub} PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_SOURCE_DIR}/plugins/sim/include ${CMAKE_SOURCE_DIR}/plugins/replay/include
    ${CMAKE_SOURCE_DIR}/plugins/console/include ${CMAKE_SOURCE_DIR}/plugins/recorder/include
    ${CMAKE_SOURCE_DIR}/plugins/dds/include ${CMAKE_SOURCE_DIR}/libs/imu_io/include)
  target_link_libraries(fuzz_stub_${stub} PRIVATE Eigen3::Eigen)
  set_target_properties(fuzz_stub_${stub} PROPERTIES OUTPUT_NAME insd_${stub} PREFIX lib
    LIBRARY_OUTPUT_DIRECTORY ${fuzz_plugin_dir}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  list(APPEND stub_targets fuzz_stub_${stub})
  math(EXPR stub_index "${stub_index} + 1")
endforeach()

# fuzz_target(<exe> <name> [DRIVER]): one target's executable, libFuzzer's main or the driver's.
function(fuzz_target exe name)
  set(sources fuzz_${name}.cpp)
  if(ARGN STREQUAL "DRIVER")
    list(APPEND sources fuzz_driver.cpp)
  endif()
  add_executable(${exe} ${sources})
  insd_target_defaults(${exe})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${fuzz_libs_${name}})
  if(name STREQUAL "config")
    target_compile_definitions(${exe} PRIVATE INSD_FUZZ_PLUGIN_DIR="${fuzz_plugin_dir}")
    add_dependencies(${exe} ${stub_targets})
  endif()
  if(name STREQUAL "state_file")
    # The state store alone (its library, insd_state, brings the loader and the config with it).
    target_sources(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/runtime/core/src/state_store.cpp)
    target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/runtime/core/include)
  endif()
  if(name STREQUAL "candump")
    target_link_libraries(${exe} PRIVATE spdlog::spdlog)
  endif()
  if(NOT ARGN STREQUAL "DRIVER")
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

if(INSD_FUZZ_ENGINE STREQUAL "libfuzzer")
  # Inside the nested clang build: the libFuzzer executables only.
  add_custom_target(fuzz_targets)
  foreach(name ${INSD_FUZZ_TARGETS})
    fuzz_target(fuzz_${name} ${name})
    add_dependencies(fuzz_targets fuzz_${name})
  endforeach()
  return()
endif()

# ---- the outer build: drivers, the data corpus, ctest entries ----

set(data_corpus_dir ${CMAKE_CURRENT_BINARY_DIR}/data-corpus)
add_test(NAME fuzz_data_corpus COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${INSD_SHARED_DATA_DIR}
         -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT_DIR=${data_corpus_dir}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/data_corpus.cmake)
set_tests_properties(fuzz_data_corpus PROPERTIES FIXTURES_SETUP fuzz_data_corpus LABELS fuzz TIMEOUT 60)

foreach(name ${INSD_FUZZ_TARGETS})
  fuzz_target(fuzz_${name}_driver ${name} DRIVER)
  add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name}_driver
           ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${data_corpus_dir}/${name})
  set_tests_properties(fuzz_${name}_corpus PROPERTIES FIXTURES_REQUIRED fuzz_data_corpus
                       LABELS fuzz TIMEOUT 120)
endforeach()

if(CMAKE_CROSSCOMPILING)
  # The libFuzzer build is a host tool; the target build runs its corpora only (under emulation).
  message(STATUS "fuzz: cross build; the fuzz targets run their corpora only (fuzz_*_corpus)")
  return()
endif()
find_program(INSD_CLANGXX NAMES clang++ clang++-18 clang++-17 clang++-16 clang++-15 clang++-14)
find_program(INSD_CLANG NAMES clang clang-18 clang-17 clang-16 clang-15 clang-14)
if(NOT INSD_CLANGXX OR NOT INSD_CLANG)
  # Under CI (CI set, as the Makefile reads it) a missing clang would silently drop the fuzzing
  # from the suite, so it stops the configure instead.
  if(NOT "$ENV{CI}" STREQUAL "")
    message(FATAL_ERROR "fuzz: clang and clang++ not found, and CI=$ENV{CI}: the libFuzzer targets "
            "(fuzz_<name>) would not be registered. Install them: deploy/install-deps.sh test "
            "(clang libclang-rt-dev)")
  endif()
  message(STATUS "fuzz: clang not found; the fuzz targets run their corpora only (fuzz_*_corpus)")
  return()
endif()

# Seconds of fuzzing per target in ctest: 8 targets x 12 s, two at a time under ctest -j2, keeps
# the whole set near a minute of make test. Raise it for a longer local run, or run the binaries
# by hand (README.md).
set(INSD_FUZZ_SECONDS 12 CACHE STRING "seconds each fuzz_<name> ctest run fuzzes")

include(ExternalProject)
set(fuzz_build ${CMAKE_BINARY_DIR}/fuzz-clang)
set(fuzz_only libs/navmath libs/nmea libs/asl libs/imu_io runtime/loader runtime/config tests/fuzz)
string(REPLACE ";" "|" fuzz_only "${fuzz_only}")
if(CMAKE_GENERATOR MATCHES "Make")
  set(fuzz_build_command $(MAKE) fuzz_targets)  # shares the outer make's job slots
else()
  set(fuzz_build_command ${CMAKE_COMMAND} --build <BINARY_DIR> --target fuzz_targets)
endif()
ExternalProject_Add(insd_fuzz_clang
  SOURCE_DIR ${CMAKE_SOURCE_DIR}
  BINARY_DIR ${fuzz_build}
  LIST_SEPARATOR |
  CMAKE_ARGS
    -DCMAKE_C_COMPILER=${INSD_CLANG} -DCMAKE_CXX_COMPILER=${INSD_CLANGXX}
    -DCMAKE_BUILD_TYPE=RelWithDebInfo
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1"
    -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link
    -DINSD_SANITIZE=address -DINSD_WERROR=OFF -DINSD_FUZZ_ENGINE=libfuzzer
    -DINSD_ONLY=${fuzz_only} -DINSD_SHARED_DATA_DIR=${INSD_SHARED_DATA_DIR}
  BUILD_COMMAND ${fuzz_build_command}
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  EXCLUDE_FROM_ALL OFF)

# Per target: the longest input, and a dictionary where the format has tokens worth knowing.
set(fuzz_max_len_nmea 4096)
set(fuzz_max_len_nmea_log 8192)
set(fuzz_max_len_asl_csv 8192)
set(fuzz_max_len_dataset 4096)
set(fuzz_max_len_config 8192)
set(fuzz_max_len_candump 8192)
set(fuzz_max_len_can_frames 2600)
foreach(name ${INSD_FUZZ_TARGETS})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${work} ${artifacts})
  set(args -max_total_time=${INSD_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
           -max_len=${fuzz_max_len_${name}} -print_final_stats=1
           -artifact_prefix=${artifacts}/${name}-)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
    list(APPEND args -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
  endif()
  # New inputs go to the first folder (work/, in the build tree); the others are only read.
  add_test(NAME fuzz_${name} COMMAND ${fuzz_build}/bin/fuzz_${name} ${args}
           ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${data_corpus_dir}/${name})
  math(EXPR timeout "${INSD_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED fuzz_data_corpus
                       LABELS fuzz TIMEOUT ${timeout})
endforeach()
