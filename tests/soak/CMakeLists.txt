# Bounded lockstep soak in `make test`: sim -> ekf + complementary -> recorder + dds through the
# real insd binary (tests/soak/soak.py), some 10 s of wall time in either build: 15 simulated
# minutes under ASan (about 70x real time), 3 simulated hours in release (about 1 400x: 15 minutes
# there are over in 0.8 s, too short for the memory verdict's four samples after warm-up). It checks
# the accounting of every ring, no skipped period, counters that only grow and VmRSS flat after
# warm-up (in the ASan build over the run's second half, once ASan's quarantine, capped at 1 MB by
# soak.py, and its caches have filled); in the ASan build LeakSanitizer also checks for leaks when
# insd exits. The long runs are `make soak` and `make load` (README, reliability section).
if(INSD_CONCURRENCY_ONLY OR CMAKE_CROSSCOMPILING)
  return()  # the TSan build runs only the concurrency tests; an emulated insd would take minutes
endif()
find_program(INSD_PYTHON3 python3)
if(NOT INSD_PYTHON3)
  message(STATUS "tests/soak: python3 not found, soak_lockstep_short not added")
  return()
endif()
if(INSD_SANITIZE STREQUAL "address")
  set(soak_sanitizer address)
  set(soak_sim_hours 0.25)
else()
  set(soak_sanitizer none)
  set(soak_sim_hours 3)
endif()
add_test(NAME soak_lockstep_short
         COMMAND ${INSD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --build ${CMAKE_BINARY_DIR}
                 --sim-hours ${soak_sim_hours} --sample-s 0.25 --warmup-fraction 0.3 --sanitizer ${soak_sanitizer})
set_tests_properties(soak_lockstep_short PROPERTIES TIMEOUT 300 LABELS "soak;spawns"
                     ENVIRONMENT "INSD_PLUGIN_PATH=${INSD_PLUGIN_OUTPUT_DIR}")
