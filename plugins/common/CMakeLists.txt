# The estimator kit: the plugin side of the filter cores, shared by the estimator plugins (ekf,
# complementary, and the next one). It lives here, not in libs/, because it is the adapter to the
# plugin contract: libs/attitude stays plain cores that know nothing of plugins (the VQF shape).
#   insd_attitude_adapter: header-only; AttitudeEstimator<Core> and the shared option fragment.
#   insd_position_adapter: AttitudeWithPosition, an attitude part beside a libs/ins position core.
# docs/adding-an-estimator.md says how a new estimator uses them.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()
add_library(insd_attitude_adapter INTERFACE)
target_include_directories(insd_attitude_adapter INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(insd_attitude_adapter INTERFACE insd_attitude insd_interfaces)

insd_add_library(insd_position_adapter SOURCES src/attitude_with_position.cpp
  LIBS insd_attitude_adapter insd_ins)
