# End-to-end: the insd binary with the real plugins and config/default.toml.
insd_add_test(test_cli SOURCES cli_test.cpp TIMEOUT 600)
if(TARGET test_cli)
  add_dependencies(test_cli insd)
endif()
