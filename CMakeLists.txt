cmake_minimum_required(VERSION 3.25)
project(insd VERSION 0.1.0 DESCRIPTION "real-time strapdown inertial navigation service" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(INSD_WERROR "treat warnings as errors (CI)" OFF)
set(INSD_SANITIZE "" CACHE STRING "sanitizers: '', 'address' (ASan+UBSan) or 'thread'")
set(INSD_ONLY "" CACHE STRING "development: configure only these folders (e.g. 'libs/navmath;runtime/core')")
option(INSD_CONCURRENCY_ONLY "configure only the concurrency tests (the TSan build)" OFF)
# A production or package build needs none of the test frameworks: -DINSD_BUILD_TESTS=OFF leaves
# out tests/ (GoogleTest, Google Benchmark, Boost are then not looked for).
option(INSD_BUILD_TESTS "build the tests and benchmarks" ON)

# Build tree mirrors the install tree: bin/ beside lib/insd/plugins/, so `insd` finds its plugins
# relative to its own executable in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(INSD_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/insd/plugins)
set(INSD_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "the read-only data sets")

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(spdlog REQUIRED)
find_package(CycloneDDS REQUIRED)
if(INSD_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()

include(cmake/InsdHelpers.cmake)
enable_testing()

add_library(insd_interfaces INTERFACE)
target_include_directories(insd_interfaces INTERFACE ${CMAKE_SOURCE_DIR}/interfaces)
target_link_libraries(insd_interfaces INTERFACE tomlplusplus::tomlplusplus)

# Every folder with a CMakeLists.txt takes part: adding a plugin, a library or a tool needs no
# edit here. Libraries first, then what uses them.
set(areas libs runtime plugins tools)
if(INSD_BUILD_TESTS)
  list(APPEND areas tests)
endif()
foreach(area ${areas})
  file(GLOB children LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/${area}/*)
  list(SORT children)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
  foreach(child ${children})
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${child})
    if(INSD_ONLY AND NOT rel IN_LIST INSD_ONLY)
      continue()
    endif()
    if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endforeach()

# `cmake --build <dir> --target concurrency_tests`: only what the ThreadSanitizer run needs.
get_property(concurrency_tests GLOBAL PROPERTY INSD_CONCURRENCY_TESTS)
add_custom_target(concurrency_tests)
if(concurrency_tests)
  add_dependencies(concurrency_tests ${concurrency_tests})
endif()

# `--target plugins`: every plugin (what a test that runs insd on real configs needs beside insd).
get_property(plugins GLOBAL PROPERTY INSD_PLUGINS)
add_custom_target(plugins)
if(plugins)
  add_dependencies(plugins ${plugins})
endif()

# `--target benches`: every benchmark binary; benches.txt lists them for `make bench` to run.
get_property(benches GLOBAL PROPERTY INSD_BENCHES)
add_custom_target(benches)
set(bench_files "")
foreach(b ${benches})
  add_dependencies(benches ${b})
  string(APPEND bench_files "$<TARGET_FILE:${b}>\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/benches.txt CONTENT "${bench_files}")

# Install rules and CPack (.deb), owned by the deployment work.
include(cmake/Packaging.cmake OPTIONAL)
