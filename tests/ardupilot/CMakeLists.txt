# The ardupilot_dds sink: the transform as ArduPilot's AP_DDS_External_Odom converts it back, and
# a reader on rt/ap/tf with ArduPilot's QoS receiving every sample on loopback.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_test(test_ardupilot_tf SOURCES tf_test.cpp LIBS insd_ardupilot_sink insd_px4_sink TIMEOUT 60)
target_compile_definitions(test_ardupilot_tf PRIVATE INSD_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           INSD_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

# The position rule of every odometry output (odom_ned_m, else p_ned_m), on what each one sends.
insd_add_test(test_odometry_position SOURCES local_position_test.cpp
              LIBS insd_ardupilot_sink insd_px4_sink insd_mavlink_sink TIMEOUT 30)

insd_add_bench(bench_ardupilot SOURCES bench_ardupilot.cpp LIBS insd_ardupilot_sink insd_px4_sink GTest::gtest)
target_compile_definitions(bench_ardupilot PRIVATE INSD_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           INSD_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
