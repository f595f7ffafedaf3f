insd_add_plugin(ekf SOURCES ekf_plugin.cpp ekf_options.cpp LIBS insd_attitude insd_ins)
