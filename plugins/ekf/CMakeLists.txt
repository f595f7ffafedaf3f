insd_add_plugin(ekf SOURCES ekf_plugin.cpp ekf_options.cpp LIBS insd_position_adapter)
