insd_add_test(test_console SOURCES console_sink_test.cpp LIBS insd_console insd_navmath ${CMAKE_DL_LIBS} TIMEOUT 120)
if(TARGET test_console AND TARGET insd_plugin_console)
  add_dependencies(test_console insd_plugin_console)
endif()
