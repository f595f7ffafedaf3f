# insd_calibration: the fitting maths of insd-calibrate (magnetometer ellipse/ellipsoid, gyro bias,
# accelerometer six-position), free of I/O so tests and tools use it alike.
insd_add_library(insd_calibration
  SOURCES src/point_cloud.cpp src/ellipse_fit_2d.cpp src/ellipsoid_fit_3d.cpp src/mag_calibrate.cpp
          src/gyro_bias.cpp src/static_detector.cpp src/six_position.cpp
  LIBS insd_navmath Eigen3::Eigen)
