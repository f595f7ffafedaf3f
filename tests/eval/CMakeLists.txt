insd_add_test(test_asl SOURCES asl_csv_test.cpp asl_dataset_test.cpp LIBS insd_asl TIMEOUT 120)
insd_add_test(test_eval SOURCES attitude_error_test.cpp evaluate_test.cpp recording_test.cpp LIBS insd_eval TIMEOUT 120)
