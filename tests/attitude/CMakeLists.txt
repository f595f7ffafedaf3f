insd_add_test(test_attitude SOURCES complementary_test.cpp LIBS insd_attitude)
insd_add_test(test_attitude_broad SOURCES broad_complementary_test.cpp
  LIBS insd_attitude insd_asl insd_eval LABELS accuracy)
