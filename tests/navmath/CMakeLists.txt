insd_add_test(test_navmath SOURCES rotation_test.cpp wgs84_test.cpp rest_detector_test.cpp thrust_ratio_test.cpp LIBS insd_navmath)
