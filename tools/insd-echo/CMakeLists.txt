# insd-echo: `ros2 topic echo` for insd's DDS topics, plus --stats and --list.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
insd_add_tool(insd-echo SOURCES main.cpp emitter.cpp printers.cpp stats.cpp LIBS insd_dds_sink)
