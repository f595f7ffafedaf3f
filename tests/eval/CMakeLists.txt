insd_add_test(test_asl SOURCES asl_csv_test.cpp asl_dataset_test.cpp LIBS insd_asl TIMEOUT 120)
# uav_scores_test also checks insd-eval's printed report, so the tool's report.cpp is built in.
insd_add_test(test_eval SOURCES attitude_error_test.cpp displacement_test.cpp evaluate_test.cpp recording_test.cpp uav_scores_test.cpp
  ${CMAKE_SOURCE_DIR}/tools/insd-eval/report.cpp LIBS insd_eval TIMEOUT 120)
