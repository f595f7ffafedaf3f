# Shared build settings and the helpers every folder uses.

set(INSD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused
    -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# GCC 12 reports -Wrestrict inside libstdc++'s own std::string code at -O2/-O3 (GCC PR105651), a
# false positive in no code of ours; silence that one diagnostic rather than the build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND INSD_WARNINGS -Wno-restrict)
endif()
if(INSD_WERROR)
  list(APPEND INSD_WARNINGS -Werror)
  # GCC's flow-based diagnostics change with the optimisation level (a build at -O1 reports what
  # -O0 and -O2 do not, often wrongly): still shown, but they do not fail the build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND INSD_WARNINGS -Wno-error=format-truncation -Wno-error=maybe-uninitialized
         -Wno-error=stringop-truncation -Wno-error=stringop-overflow -Wno-error=array-bounds
         -Wno-error=null-dereference -Wno-error=dangling-pointer)
  endif()
endif()

if(INSD_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(INSD_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT INSD_SANITIZE STREQUAL "")
  message(FATAL_ERROR "INSD_SANITIZE must be '', 'address' or 'thread', not '${INSD_SANITIZE}'")
endif()

# insd_target_defaults(target): warnings and the interfaces include path.
function(insd_target_defaults target)
  target_compile_options(${target} PRIVATE ${INSD_WARNINGS})
  target_link_libraries(${target} PUBLIC insd_interfaces)
endfunction()

# insd_add_library(name SOURCES ... [LIBS ...]): a static library with a public include/ folder.
function(insd_add_library name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  insd_target_defaults(${name})
  target_link_libraries(${name} PUBLIC ${A_LIBS})
endfunction()

# insd_add_plugin(name SOURCES ... [LIBS ...]): builds lib/insd/plugins/libinsd_<name>.so.
function(insd_add_plugin name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  if(INSD_CONCURRENCY_ONLY)
    return()
  endif()
  insd_add_plugin_module(insd_plugin_${name} SOURCES ${A_SOURCES} OUTPUT_NAME insd_${name}
                         DIR ${INSD_PLUGIN_OUTPUT_DIR} INLINES_HIDDEN)
  target_link_libraries(insd_plugin_${name} PRIVATE ${A_LIBS})
  install(TARGETS insd_plugin_${name} LIBRARY DESTINATION lib/insd/plugins)
  set_property(GLOBAL APPEND PROPERTY INSD_PLUGINS insd_plugin_${name})
endfunction()

# A GoogleTest skip exits 0, which ctest would count as a pass. Every test binary's main
# (tests/support/gtest_main.cpp) prints each skipped case by name, and this line when every case
# that ran was skipped, so ctest shows such a binary as skipped; under CI a skip the allow-list
# does not name fails its case (tests/support/skip_policy.hpp).
set(INSD_EVERY_SKIPPED_LINE "insd-test: every case of this binary skipped")
set(INSD_SKIP_ALLOWLIST ${CMAKE_SOURCE_DIR}/tests/support/skip_allowlist.txt)

# insd_gtest_main_library(target allowlist): the static library holding that main, reading
# `allowlist` (made once per name, by the first test that needs it).
function(insd_gtest_main_library target allowlist)
  if(TARGET ${target})
    return()
  endif()
  set(dir ${CMAKE_SOURCE_DIR}/tests/support)
  add_library(${target} STATIC ${dir}/gtest_main.cpp ${dir}/skip_policy.cpp)
  insd_target_defaults(${target})
  target_include_directories(${target} PUBLIC ${dir})
  target_compile_definitions(${target} PRIVATE INSD_SKIP_ALLOWLIST="${allowlist}"
                             INSD_EVERY_SKIPPED_LINE="${INSD_EVERY_SKIPPED_LINE}")
  target_link_libraries(${target} PUBLIC GTest::gtest)
endfunction()

# insd_add_test(name SOURCES ... [LIBS ...] [LABELS ...] [CONCURRENCY] [TIMEOUT s]):
# a GoogleTest binary run by ctest, one ctest test per binary (per-case registration would start
# each binary once per case: about 13x the process starts, each slow under qemu, and re-loading
# the data sets of suite fixtures). CONCURRENCY tests are also built and run under TSan.
# Tests see INSD_PLUGIN_PATH (the built plugins), INSD_SOURCE_DIR and INSD_DATA_DIR.
function(insd_add_test name)
  cmake_parse_arguments(A "CONCURRENCY" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(INSD_CONCURRENCY_ONLY AND NOT A_CONCURRENCY)
    return()
  endif()
  insd_gtest_main_library(insd_gtest_main ${INSD_SKIP_ALLOWLIST})
  add_executable(${name} ${A_SOURCES})
  insd_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest insd_gtest_main Threads::Threads)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  set(labels ${A_LABELS})
  if(A_CONCURRENCY)
    list(APPEND labels concurrency)
    set_property(GLOBAL APPEND PROPERTY INSD_CONCURRENCY_TESTS ${name})
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set(environment "INSD_PLUGIN_PATH=${INSD_PLUGIN_OUTPUT_DIR}" "INSD_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
      "INSD_DATA_DIR=${INSD_SHARED_DATA_DIR}" "INSD_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
  # A cross build whose tests run under an emulator (deploy/aarch64-linux-gnu.cmake): ctest starts
  # the test through it, and the test puts INSD_TEST_EXEC_WRAPPER in front of any program of this
  # build it starts itself; wall-clock bounds stretch by INSD_TEST_TIME_SCALE.
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " wrapper)
    list(APPEND environment "INSD_TEST_EXEC_WRAPPER=${wrapper}" "INSD_TEST_TIME_SCALE=${INSD_TEST_TIME_SCALE}")
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${labels}" ENVIRONMENT "${environment}"
                       SKIP_REGULAR_EXPRESSION "${INSD_EVERY_SKIPPED_LINE}")
endfunction()

# What a tool and a bench share: an executable with the project's defaults, not built at all in
# a concurrency-only build (the caller checks `if(TARGET name)`).
function(insd_add_executable_ name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  if(INSD_CONCURRENCY_ONLY)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  insd_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
endfunction()

# insd_add_tool(name SOURCES ... [LIBS ...]): a command-line tool in bin/.
function(insd_add_tool name)
  insd_add_executable_(${name} ${ARGN})
  if(TARGET ${name})
    install(TARGETS ${name} RUNTIME DESTINATION bin)
  endif()
endfunction()

# insd_add_bench(name SOURCES ... [LIBS ...]): a Google Benchmark binary (target `benches` builds
# all, and lists them in benches.txt for `make bench`).
function(insd_add_bench name)
  insd_add_executable_(${name} ${ARGN})
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE benchmark::benchmark Threads::Threads)
    set_property(GLOBAL APPEND PROPERTY INSD_BENCHES ${name})
  endif()
endfunction()

# insd_add_plugin_module(target SOURCES ... OUTPUT_NAME name DIR folder [INLINES_HIDDEN]): a plugin
# library (lib<name>.so in `folder`, only the descriptor exported): each plugin of insd_add_plugin,
# and the plugins only tests load, built into folders of their own so that they are never listed
# with the real ones.
function(insd_add_plugin_module target)
  cmake_parse_arguments(A "INLINES_HIDDEN" "OUTPUT_NAME;DIR" "SOURCES" ${ARGN})
  add_library(${target} MODULE ${A_SOURCES})
  insd_target_defaults(${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${A_OUTPUT_NAME} PREFIX lib
    LIBRARY_OUTPUT_DIRECTORY ${A_DIR} CXX_VISIBILITY_PRESET hidden)
  if(A_INLINES_HIDDEN)
    set_target_properties(${target} PROPERTIES VISIBILITY_INLINES_HIDDEN ON)
  endif()
endfunction()

# insd_add_dds_types(prefix IDL file... [INCLUDES dir...] [LIBS lib...]): the C types idlc generates
# from the IDL files, as the static library prefix_types (idlc_generate() gives an INTERFACE target,
# prefix_idl, whose sources would be compiled again in every user; they are compiled once here).
# Default extensibility final, as ROS 2 and PX4 need.
function(insd_add_dds_types prefix)
  cmake_parse_arguments(A "" "" "IDL;INCLUDES;LIBS" ${ARGN})
  idlc_generate(TARGET ${prefix}_idl FILES ${A_IDL} INCLUDES ${A_INCLUDES} DEFAULT_EXTENSIBILITY final)
  get_target_property(generated ${prefix}_idl INTERFACE_SOURCES)
  add_library(${prefix}_types STATIC ${generated})
  add_dependencies(${prefix}_types ${prefix}_idl_generate)
  target_include_directories(${prefix}_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(${prefix}_types PUBLIC ${A_LIBS} CycloneDDS::ddsc)
endfunction()

# insd_test_depends(test target...): builds each of the targets this build has before `test` (a test
# that starts insd or loads real plugins; a target the build leaves out is passed over).
function(insd_test_depends test)
  foreach(needed ${ARGN})
    if(TARGET ${needed})
      add_dependencies(${test} ${needed})
    endif()
  endforeach()
endfunction()
