# insd-calibrate: records from a live source (through the runtime) or reads an ASL data set, fits
# with insd_calibration, writes the [source.calibration] table and a gnuplot figure.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
# The recorder and output helpers as a library, so tests drive the same code as the tool.
insd_add_library(insd_calibrate_support
  SOURCES src/live_recorder.cpp src/calibration_toml.cpp src/mag_plot.cpp
  LIBS insd_calibration insd_runtime insd_config insd_loader tomlplusplus::tomlplusplus)
insd_add_tool(insd-calibrate SOURCES main.cpp
  LIBS insd_calibrate_support insd_calibration insd_asl spdlog::spdlog)
