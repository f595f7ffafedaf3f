# The web sink: Foxglove WebSocket + dashboard. Boost.Beast (header-only, libboost-dev) serves
# HTTP and WebSocket; nlohmann-json (header-only) reads the clients' requests. A static core
# (tests link it directly) and the loadable "web" plugin; the dashboard's files (www/) go to
# share/insd/web in the build tree and the install tree alike, where the plugin looks for them.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

insd_add_library(insd_web_core
  SOURCES src/json_writer.cpp src/channels.cpp src/ws_server.cpp src/web_sink.cpp
  LIBS insd_navmath Eigen3::Eigen Boost::boost nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads ${CMAKE_DL_LIBS})
# Beast is header-only: one asio thread of our own, no Boost library to link.
target_compile_definitions(insd_web_core PUBLIC BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
set_target_properties(insd_web_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
insd_add_plugin(web SOURCES src/web_plugin.cpp LIBS insd_web_core)

file(GLOB insd_web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/www/*)
set(insd_web_out ${CMAKE_BINARY_DIR}/share/insd/web)
set(insd_web_copies "")
foreach(f ${insd_web_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${insd_web_out}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${insd_web_out}/${name}
                     DEPENDS ${f} COMMENT "web: ${name}")
  list(APPEND insd_web_copies ${insd_web_out}/${name})
endforeach()
add_custom_target(insd_web_files DEPENDS ${insd_web_copies})
add_dependencies(insd_plugin_web insd_web_files)
install(FILES ${insd_web_files} DESTINATION share/insd/web)
