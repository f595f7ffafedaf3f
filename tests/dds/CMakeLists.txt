if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# Fallbacks for running a test binary by hand; ctest sets INSD_SOURCE_DIR / INSD_BIN_DIR.
set(dds_test_defs INSD_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}" INSD_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

insd_add_test(test_dds_frames SOURCES frames_test.cpp LIBS insd_dds_sink TIMEOUT 60)
insd_add_test(test_dds_wire SOURCES wire_format_test.cpp LIBS insd_dds_sink TIMEOUT 60)
target_compile_definitions(test_dds_wire PRIVATE ${dds_test_defs})

# Two-process tests: the sink here, insd-echo (built first) as the subscriber.
insd_add_test(test_dds_loopback SOURCES loopback_test.cpp LIBS insd_dds_sink TIMEOUT 180)
target_compile_definitions(test_dds_loopback PRIVATE ${dds_test_defs})
add_dependencies(test_dds_loopback insd-echo)
insd_add_test(test_dds_failure SOURCES failure_test.cpp LIBS insd_dds_sink TIMEOUT 180)
target_compile_definitions(test_dds_failure PRIVATE ${dds_test_defs})
add_dependencies(test_dds_failure insd-echo)

insd_add_bench(bench_dds SOURCES bench_dds.cpp LIBS insd_dds_sink GTest::gtest)
target_compile_definitions(bench_dds PRIVATE ${dds_test_defs})
add_dependencies(bench_dds insd-echo)

# End to end with the service itself (skips itself when insd is not built).
insd_add_test(test_dds_end_to_end SOURCES end_to_end_test.cpp LIBS insd_dds_sink TIMEOUT 120)
target_compile_definitions(test_dds_end_to_end PRIVATE ${dds_test_defs})
add_dependencies(test_dds_end_to_end insd-echo)
foreach(needed insd insd_plugin_sim insd_plugin_complementary)
  if(TARGET ${needed})
    add_dependencies(test_dds_end_to_end ${needed})
  endif()
endforeach()

# insd-echo's YAML/JSON writer, compiled straight from the tool's folder.
insd_add_test(test_dds_echo_emitter SOURCES emitter_test.cpp ${CMAKE_SOURCE_DIR}/tools/insd-echo/emitter.cpp TIMEOUT 30)
target_include_directories(test_dds_echo_emitter PRIVATE ${CMAKE_SOURCE_DIR}/tools/insd-echo)
insd_add_test(test_dds_messages SOURCES messages_test.cpp LIBS insd_dds_sink TIMEOUT 30)
