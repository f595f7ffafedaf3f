# Attitude filter cores: no I/O, threads, TOML or logging (the plugins adapt them to the runtime).
insd_add_library(insd_attitude
  SOURCES src/alignment.cpp src/complementary_filter.cpp src/handover_motor_field.cpp src/nav_output.cpp
          src/mag_gate.cpp src/euler_model.cpp src/euler_ekf.cpp src/mekf.cpp
  LIBS insd_navmath Eigen3::Eigen)
