# insd_loader: finds, checks and dlopens plugin libraries.
insd_add_library(insd_loader
  SOURCES src/plugin_loader.cpp src/file_safety.cpp src/closest_name.cpp
  LIBS ${CMAKE_DL_LIBS})
