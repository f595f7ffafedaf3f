# insd-accuracy is a python3 script (standard library only), copied into bin/ beside insd and
# insd-eval so that `make accuracy` runs build/release/bin/insd-accuracy --build build/release.
if(NOT INSD_CONCURRENCY_ONLY)
  configure_file(insd-accuracy.py ${CMAKE_BINARY_DIR}/bin/insd-accuracy @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/insd-accuracy DESTINATION bin)
endif()
