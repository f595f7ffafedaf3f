insd_add_library(insd_navmath SOURCES src/rotation.cpp src/wgs84.cpp LIBS Eigen3::Eigen)
