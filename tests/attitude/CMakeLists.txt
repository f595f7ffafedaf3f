insd_add_test(test_attitude
  SOURCES complementary_test.cpp euler_model_test.cpp mekf_test.cpp seed_experiments_test.cpp
  LIBS insd_attitude)
insd_add_test(test_attitude_broad SOURCES broad_complementary_test.cpp broad_ekf_test.cpp
  LIBS insd_attitude insd_asl insd_eval LABELS accuracy)
insd_add_bench(bench_attitude SOURCES attitude_bench.cpp LIBS insd_attitude)
