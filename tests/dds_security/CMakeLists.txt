# DDS Security on loopback: a test PKI made at test time (deploy/dds-security/make-test-pki.sh),
# the secure sink and insd itself publishing, insd-echo and secure_peer as the other identities.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

# The intruder's side, a process per identity (see secure_peer.cpp).
add_executable(secure_peer secure_peer.cpp)
insd_target_defaults(secure_peer)
target_link_libraries(secure_peer PRIVATE insd_dds_sink)

set(dds_security_test_defs INSD_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}" INSD_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
insd_add_test(test_dds_security SOURCES security_test.cpp LIBS insd_dds_sink TIMEOUT 240)
target_compile_definitions(test_dds_security PRIVATE ${dds_security_test_defs})
add_dependencies(test_dds_security insd-echo secure_peer)

# With the service itself (skips itself when insd is not built); spawns insd, so cross-test skips it.
insd_add_test(test_dds_security_insd SOURCES insd_network_input_test.cpp LIBS insd_dds_sink insd_mavlink TIMEOUT 240
  LABELS spawns)
target_compile_definitions(test_dds_security_insd PRIVATE ${dds_security_test_defs})
add_dependencies(test_dds_security_insd insd-echo)
insd_test_depends(test_dds_security_insd insd insd_plugin_sim insd_plugin_complementary insd_plugin_dds
                  insd_plugin_px4_dds insd_plugin_ardupilot_dds insd_plugin_mavlink)
