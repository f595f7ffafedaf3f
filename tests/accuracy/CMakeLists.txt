# The README's headline accuracy figures, held through the whole service: insd-accuracy replays
# every data set (replay -> estimator -> recorder -> insd-eval) and checks headline.toml (each
# figure within its bound, each bound within 15 % of the README's figure, the README's figure what
# was measured). Host builds only: under qemu-aarch64 the replays take tens of minutes and add
# nothing the host run does not check (the arm64 unit tests cover the same code).
if(INSD_CONCURRENCY_ONLY OR CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter)  # tomllib
add_test(NAME accuracy_headline
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_BINARY_DIR}/bin/insd-accuracy --build ${CMAKE_BINARY_DIR} --no-seed
                 --check ${CMAKE_CURRENT_SOURCE_DIR}/headline.toml --json ${CMAKE_BINARY_DIR}/accuracy-check.json)
set_tests_properties(accuracy_headline PROPERTIES TIMEOUT 1500 LABELS accuracy
                     ENVIRONMENT "INSD_DATA_DIR=${INSD_SHARED_DATA_DIR}")

# The README's UAV rows and seed table, held the same way. Their data are simulated into the
# build tree (plugins/sim: the uav_flights and seed_scenarios targets), so a test build makes them.
add_custom_target(accuracy_simulated_data ALL)
add_dependencies(accuracy_simulated_data uav_flights seed_scenarios)
add_test(NAME accuracy_uav
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_BINARY_DIR}/bin/insd-accuracy --build ${CMAKE_BINARY_DIR} --no-seed
                 --data ${CMAKE_BINARY_DIR}/uav-data --estimators ekf
                 --check ${CMAKE_CURRENT_SOURCE_DIR}/uav_headline.toml --json ${CMAKE_BINARY_DIR}/accuracy-uav.json)
set_tests_properties(accuracy_uav PROPERTIES TIMEOUT 1500 LABELS accuracy)
add_test(NAME accuracy_uav_heldout
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_BINARY_DIR}/bin/insd-accuracy --build ${CMAKE_BINARY_DIR} --no-seed
                 --data ${CMAKE_BINARY_DIR}/uav-heldout --estimators ekf
                 --check ${CMAKE_CURRENT_SOURCE_DIR}/uav_heldout_headline.toml
                 --json ${CMAKE_BINARY_DIR}/accuracy-uav-heldout.json)
set_tests_properties(accuracy_uav_heldout PROPERTIES TIMEOUT 1500 LABELS accuracy)
add_test(NAME accuracy_seed
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_BINARY_DIR}/bin/insd-accuracy --build ${CMAKE_BINARY_DIR} --seed-only
                 --check ${CMAKE_CURRENT_SOURCE_DIR}/seed_headline.toml --json ${CMAKE_BINARY_DIR}/accuracy-seed.json)
set_tests_properties(accuracy_seed PROPERTIES TIMEOUT 1500 LABELS accuracy)
