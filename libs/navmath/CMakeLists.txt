insd_add_library(insd_navmath SOURCES src/rotation.cpp src/wgs84.cpp src/rest_detector.cpp src/thrust_ratio.cpp LIBS Eigen3::Eigen)
