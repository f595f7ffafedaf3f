# Loader tests, and the small test plugins the loader and config tests load. The plugins go to
# their own folder (not lib/insd/plugins), so they are never listed with the real plugins.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

set(INSD_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/test_plugins)

function(insd_test_plugin target file_name source)
  insd_add_plugin_module(${target} SOURCES ${source} OUTPUT_NAME insd_${file_name} DIR ${INSD_TEST_PLUGIN_DIR}
                       INLINES_HIDDEN)
endfunction()

insd_test_plugin(insd_test_plugin_source test_source plugins/test_source.cpp)
insd_test_plugin(insd_test_plugin_estimator test_estimator plugins/test_estimator.cpp)
target_compile_definitions(insd_test_plugin_estimator PRIVATE TEST_ESTIMATOR_NAME="test_estimator")
insd_test_plugin(insd_test_plugin_fallback test_fallback plugins/test_estimator.cpp)
target_compile_definitions(insd_test_plugin_fallback PRIVATE TEST_ESTIMATOR_NAME="test_fallback")
insd_test_plugin(insd_test_plugin_sink test_sink plugins/test_sink.cpp)
insd_test_plugin(insd_test_plugin_abi_mismatch abi_mismatch plugins/abi_mismatch.cpp)

insd_add_test(test_loader SOURCES plugin_loader_test.cpp closest_name_test.cpp
  LIBS insd_loader ${CMAKE_DL_LIBS} TIMEOUT 60)
target_compile_definitions(test_loader PRIVATE INSD_TEST_PLUGIN_DIR="${INSD_TEST_PLUGIN_DIR}")
add_dependencies(test_loader insd_test_plugin_source insd_test_plugin_estimator
  insd_test_plugin_fallback insd_test_plugin_sink insd_test_plugin_abi_mismatch)
