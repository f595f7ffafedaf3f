insd_add_test(test_sim
  SOURCES sim_run_test.cpp sim_kinematics_test.cpp sim_sensors_test.cpp sim_options_test.cpp
          sim_allocation_test.cpp counting_new.cpp
          multirotor_truth_test.cpp multirotor_sensors_test.cpp baro_model_test.cpp robot_effects_test.cpp
  LIBS insd_sim insd_navmath ${CMAKE_DL_LIBS}
  TIMEOUT 300)
if(TARGET test_sim)
  # The multirotor tests fly the shipped config (tests/sim/multirotor_fixture.hpp).
  target_compile_definitions(test_sim PRIVATE INSD_SIM_UAV_CONFIG="${CMAKE_SOURCE_DIR}/config/sim-uav.toml")
endif()
if(TARGET test_sim AND TARGET insd_plugin_sim)
  add_dependencies(test_sim insd_plugin_sim)
endif()
insd_add_bench(bench_sim SOURCES bench_sim.cpp LIBS insd_sim insd_navmath GTest::gtest)
# A written UAV flight replays bit for bit and scores (insd + replay + recorder + insd-eval).
insd_add_test(test_sim_uav_dataset SOURCES uav_flight_dataset_test.cpp TIMEOUT 600)
if(TARGET test_sim_uav_dataset)
  target_compile_definitions(test_sim_uav_dataset PRIVATE INSD_CMAKE_COMMAND="${CMAKE_COMMAND}")
  add_dependencies(test_sim_uav_dataset insd insd-eval insd_plugin_sim insd_plugin_replay insd_plugin_recorder
                   insd_plugin_ekf insd_plugin_complementary)
endif()
