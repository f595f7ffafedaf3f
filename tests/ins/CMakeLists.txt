# Drive replay helper shared by the accuracy tests and the report tool.
add_library(insd_ins_drive STATIC drive_runner.cpp)
insd_target_defaults(insd_ins_drive)
target_include_directories(insd_ins_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(insd_ins_drive PUBLIC insd_ins insd_asl insd_eval insd_nmea)

# Accuracy table of both position models on the nav drives (not a test: prints figures).
if(NOT INSD_CONCURRENCY_ONLY)
  add_executable(ins_drive_report ins_drive_report.cpp)
  insd_target_defaults(ins_drive_report)
  target_link_libraries(ins_drive_report PRIVATE insd_ins_drive)
  add_executable(uav_baro_report uav_baro_report.cpp)
  insd_target_defaults(uav_baro_report)
  target_link_libraries(uav_baro_report PRIVATE insd_ins_drive)
endif()

add_library(insd_ins_synthetic STATIC synthetic.cpp)
insd_target_defaults(insd_ins_synthetic)
target_include_directories(insd_ins_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(insd_ins_synthetic PUBLIC insd_ins)

# 600 s each: the 25-state INS under qemu (make cross-test) on a loaded machine took over 120 s
# for the estimator and baro tests; a timeout only bounds a hang.
insd_add_test(test_ins_mechanisation SOURCES mechanisation_test.cpp LIBS insd_ins_synthetic TIMEOUT 600)
insd_add_test(test_ins_jacobians SOURCES jacobian_test.cpp LIBS insd_ins TIMEOUT 600)
insd_add_test(test_ins_estimator SOURCES estimator_test.cpp in_motion_alignment_test.cpp gnss_updates_test.cpp
                ins_filter_test.cpp rest_updates_test.cpp LIBS insd_ins_synthetic insd_config TIMEOUT 600)
insd_add_test(test_ins_baro SOURCES baro_fusion_test.cpp LIBS insd_ins_synthetic insd_sim TIMEOUT 600)
insd_add_test(test_ins_alignment SOURCES alignment_test.cpp LIBS insd_ins_synthetic TIMEOUT 600)
insd_add_test(test_ins_seed SOURCES seed_test.cpp LIBS insd_ins_synthetic TIMEOUT 600)
# 900 s: the car drives through the 25-state INS take over 300 s under qemu (make cross-test).
insd_add_test(test_ins_drive_accuracy SOURCES drive_accuracy_test.cpp LIBS insd_ins_drive LABELS accuracy TIMEOUT 900)

# Tests that fly the simulated multirotor through the INS in process (the sim's static core):
# rotor-drag fusion, and the motor field at the magnetometer (motor_field_compensation.hpp).
function(insd_add_uav_ins_test name source)
  # 900 s: the drag test flies its outage five times (about 100 s under ASan, 300 s under qemu).
  insd_add_test(${name} SOURCES ${source} uav_flight_runner.cpp LIBS insd_ins insd_sim insd_navmath TIMEOUT 900)
  if(TARGET ${name})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE INSD_SIM_UAV_CONFIG="${CMAKE_SOURCE_DIR}/config/sim-uav.toml"
                                                 INSD_SIM_FLIGHTS_DIR="${CMAKE_SOURCE_DIR}/plugins/sim/flights")
  endif()
endfunction()
if(TARGET insd_sim)
  insd_add_uav_ins_test(test_ins_drag drag_fusion_test.cpp)
  if(TEST test_ins_drag)
    # An accuracy comparison (ten outage flights), not a numerics check: under qemu it passed its
    # 900 s only alone, and test_ins_uav_flights runs the same INS and sim code emulated.
    set_property(TEST test_ins_drag APPEND PROPERTY LABELS native-only)
  endif()
  insd_add_uav_ins_test(test_ins_motor_field motor_field_test.cpp)
  insd_add_uav_ins_test(test_ins_gyro_scale gyro_scale_test.cpp)
  insd_add_uav_ins_test(test_ins_uav_flights uav_flight_accuracy_test.cpp)
  # The heading's diagnosis on a flight file (not a test: prints figures; uav_heading_report.cpp).
  if(NOT INSD_CONCURRENCY_ONLY AND TARGET GTest::gtest)
    add_executable(uav_heading_report uav_heading_report.cpp uav_flight_runner.cpp)
    insd_target_defaults(uav_heading_report)
    target_include_directories(uav_heading_report PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(uav_heading_report PRIVATE INSD_SIM_UAV_CONFIG="${CMAKE_SOURCE_DIR}/config/sim-uav.toml")
    target_link_libraries(uav_heading_report PRIVATE insd_ins insd_sim insd_navmath GTest::gtest)

    # The outage's error budget over development flights (not a test: prints figures).
    add_executable(uav_outage_budget uav_outage_budget.cpp uav_flight_runner.cpp)
    insd_target_defaults(uav_outage_budget)
    target_include_directories(uav_outage_budget PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(uav_outage_budget PRIVATE insd_ins insd_sim insd_navmath GTest::gtest)
    target_compile_definitions(uav_outage_budget PRIVATE INSD_SIM_UAV_CONFIG="${CMAKE_SOURCE_DIR}/config/sim-uav.toml")
  endif()
endif()

# The rest-to-rest bridge of the local position (rest_bridge.hpp), on synthetic drives.
insd_add_test(test_ins_rest_bridge SOURCES rest_bridge_test.cpp LIBS insd_ins)

# The local position and the GNSS wander states on the simulated seed robot (plugins/sim in process).
# 1200 s: it took 501 s under qemu on a loaded machine (make cross-test), too close to 600.
if(TARGET insd_sim)
  insd_add_test(test_ins_local_position SOURCES local_position_test.cpp
                LIBS insd_ins insd_sim insd_navmath TIMEOUT 1200)
  if(TARGET test_ins_local_position)
    target_include_directories(test_ins_local_position PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim)
  endif()
endif()

# The IMU noise presets: from each source's site (sim, imu_i2c, imu_can, replay) into the INS.
if(TARGET insd_sim AND TARGET insd_imu_io)
  insd_add_test(test_ins_imu_presets SOURCES imu_noise_preset_test.cpp
                LIBS insd_ins insd_sim insd_imu_io insd_asl insd_config TIMEOUT 60)
  if(TARGET test_ins_imu_presets)
    target_include_directories(test_ins_imu_presets PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim)
    target_compile_definitions(test_ins_imu_presets PRIVATE INSD_SIM_UAV_CONFIG="${CMAKE_SOURCE_DIR}/config/sim-uav.toml")
  endif()
endif()
