insd_add_test(test_sim
  SOURCES sim_run_test.cpp sim_kinematics_test.cpp sim_sensors_test.cpp sim_options_test.cpp
          sim_allocation_test.cpp counting_new.cpp
  LIBS insd_sim insd_navmath ${CMAKE_DL_LIBS}
  TIMEOUT 300)
if(TARGET test_sim AND TARGET insd_plugin_sim)
  add_dependencies(test_sim insd_plugin_sim)
endif()
insd_add_bench(bench_sim SOURCES bench_sim.cpp LIBS insd_sim insd_navmath GTest::gtest)
