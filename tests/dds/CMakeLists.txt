if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# Fallbacks for running a test binary by hand; ctest sets INSD_SOURCE_DIR / INSD_BIN_DIR.
set(dds_test_defs INSD_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}" INSD_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
# A test or bench that runs insd-echo (built first) as its subscriber.
function(dds_test_with_echo target)
  target_compile_definitions(${target} PRIVATE ${dds_test_defs})
  add_dependencies(${target} insd-echo)
endfunction()

insd_add_test(test_dds_frames SOURCES frames_test.cpp LIBS insd_dds_sink TIMEOUT 60)
insd_add_test(test_dds_wire SOURCES wire_format_test.cpp LIBS insd_dds_sink TIMEOUT 60)
target_compile_definitions(test_dds_wire PRIVATE ${dds_test_defs})
insd_add_test(test_dds_instance_hold SOURCES instance_hold_test.cpp LIBS insd_dds_sink TIMEOUT 60)
target_compile_definitions(test_dds_instance_hold PRIVATE ${dds_test_defs})

# Two-process tests: the sink here, insd-echo (built first) as the subscriber.
insd_add_test(test_dds_loopback SOURCES loopback_test.cpp LIBS insd_dds_sink TIMEOUT 180)
dds_test_with_echo(test_dds_loopback)
insd_add_test(test_dds_failure SOURCES failure_test.cpp LIBS insd_dds_sink TIMEOUT 180)
dds_test_with_echo(test_dds_failure)

insd_add_bench(bench_dds SOURCES bench_dds.cpp LIBS insd_dds_sink GTest::gtest)
dds_test_with_echo(bench_dds)

# End to end with the service itself (skips itself when insd is not built).
insd_add_test(test_dds_end_to_end SOURCES end_to_end_test.cpp LIBS insd_dds_sink TIMEOUT 120)
dds_test_with_echo(test_dds_end_to_end)
insd_test_depends(test_dds_end_to_end insd insd_plugin_sim insd_plugin_complementary)

# insd-echo's YAML/JSON writer, compiled straight from the tool's folder.
insd_add_test(test_dds_echo_emitter SOURCES emitter_test.cpp ${CMAKE_SOURCE_DIR}/tools/insd-echo/emitter.cpp TIMEOUT 30)
target_include_directories(test_dds_echo_emitter PRIVATE ${CMAKE_SOURCE_DIR}/tools/insd-echo)
insd_add_test(test_dds_messages SOURCES messages_test.cpp LIBS insd_dds_sink TIMEOUT 30)
