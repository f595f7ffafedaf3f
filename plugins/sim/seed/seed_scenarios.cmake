# The seed-grade robot scenarios as ASL data sets in the build tree (never committed):
#   cmake --build build/release --target seed_scenarios
#   build/release/bin/insd-accuracy --build build/release      (its seed table, ekf vs VQF)
# Two sets of the same scenarios: seed-data/seed/ (the set the ekf was tuned on) and
# seed-data/seed-heldout/ (other seeds, hence other turn-on biases, scale errors, noise and GPS
# wander), so a figure can be checked on data it was not tuned on.
set(INSD_SEED_SCENARIOS seed_static_10min seed_pitch_holds seed_yaw_holds seed_drive_1m seed_tour)
set(INSD_SEED_SETS "seed:101" "seed-heldout:201")
set(seed_dir ${CMAKE_CURRENT_SOURCE_DIR}/seed)
set(seed_outputs)
foreach(set_and_base ${INSD_SEED_SETS})
  string(REPLACE ":" ";" parts "${set_and_base}")
  list(GET parts 0 set_name)
  list(GET parts 1 seed)
  foreach(scenario ${INSD_SEED_SCENARIOS})
    set(dir ${CMAKE_BINARY_DIR}/seed-data/${set_name}/${scenario})
    add_custom_command(
      OUTPUT ${dir}/dataset.toml
      COMMAND ${CMAKE_COMMAND} -DINSD=$<TARGET_FILE:insd> -DPLUGINS=${INSD_PLUGIN_OUTPUT_DIR}
              -DSCENARIO_FILE=${seed_dir}/${scenario}.toml -DTEMPLATE=${seed_dir}/seed_robot.toml.in
              -DSEED=${seed} -DOUT=${dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_seed.cmake
      DEPENDS ${seed_dir}/${scenario}.toml ${seed_dir}/seed_robot.toml.in
              ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_seed.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/flights/record_flight.cmake
              insd insd_plugin_sim insd_plugin_ekf insd_plugin_complementary insd_plugin_recorder
      COMMENT "Recording the seed-grade scenario ${set_name}/${scenario} (seed ${seed})"
      VERBATIM)
    list(APPEND seed_outputs ${dir}/dataset.toml)
    math(EXPR seed "${seed} + 1")
  endforeach()
endforeach()
add_custom_target(seed_scenarios DEPENDS ${seed_outputs})
