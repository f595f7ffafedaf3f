# insd-accuracy is a python3 script (standard library only), copied into bin/ beside insd and
# insd-eval so that `make accuracy` runs build/release/bin/insd-accuracy --build build/release.
if(NOT INSD_CONCURRENCY_ONLY)
  configure_file(insd-accuracy.py ${CMAKE_BINARY_DIR}/bin/insd-accuracy @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  # Its seed table (ekf vs VQF on the seed-grade scenarios), imported from beside it.
  configure_file(seed_table.py ${CMAKE_BINARY_DIR}/bin/insd_seed_table.py COPYONLY)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/insd-accuracy DESTINATION bin)
  install(FILES ${CMAKE_BINARY_DIR}/bin/insd_seed_table.py DESTINATION bin)
endif()
