# The console sink: a static core (tests link it directly) and the loadable "console" plugin.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_library(insd_console SOURCES src/console_sink.cpp LIBS insd_navmath Eigen3::Eigen)
set_target_properties(insd_console PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
insd_add_plugin(console SOURCES src/console_plugin.cpp LIBS insd_console)
