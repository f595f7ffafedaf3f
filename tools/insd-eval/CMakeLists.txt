insd_add_tool(insd-eval SOURCES main.cpp report.cpp plot.cpp LIBS insd_eval)
