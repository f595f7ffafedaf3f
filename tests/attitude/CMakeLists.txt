insd_add_test(test_attitude
  SOURCES complementary_test.cpp euler_model_test.cpp mekf_test.cpp mekf_covariance_test.cpp
          seed_experiments_test.cpp complementary_physics_test.cpp attitude_adapter_test.cpp
          handover_motor_field_test.cpp
  LIBS insd_attitude insd_attitude_adapter insd_eval)
insd_add_test(test_attitude_broad SOURCES broad_complementary_test.cpp broad_ekf_test.cpp
  LIBS insd_attitude insd_asl insd_eval LABELS accuracy)
insd_add_bench(bench_attitude SOURCES attitude_bench.cpp LIBS insd_attitude)

# The official VQF as the reference in bench_attitude (vqf/* benchmarks), with -DINSD_VQF_DIR=...
include(${CMAKE_SOURCE_DIR}/cmake/InsdVqfReference.cmake)
if(TARGET vqf_reference AND TARGET bench_attitude)
  target_sources(bench_attitude PRIVATE attitude_bench_vqf.cpp)
  target_link_libraries(bench_attitude PRIVATE vqf_reference)
endif()
