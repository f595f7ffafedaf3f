# Real-kernel tests of the I2C and CAN paths (tests/vm/README.md): a Debian kernel booted in qemu
# from an initramfs, with vcan and i2c-stub, runs the test programs below and the insd service.
# The programs are built here like any test but are not run on the host (this kernel has no CAN
# and no I2C); the one ctest case, test_vm_kernel, boots the VM and runs them inside.
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

add_executable(vm_kernel_io_test vm_can_test.cpp vm_i2c_test.cpp)
insd_target_defaults(vm_kernel_io_test)
target_include_directories(vm_kernel_io_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vm_kernel_io_test PRIVATE insd_imu_io GTest::gtest GTest::gtest_main Threads::Threads)

add_executable(vm_make_mbed_log make_mbed_log.cpp)
insd_target_defaults(vm_make_mbed_log)
target_link_libraries(vm_make_mbed_log PRIVATE Eigen3::Eigen)

set(vm_needs vm_kernel_io_test vm_make_mbed_log insd insd_plugin_imu_can insd_plugin_imu_i2c
    insd_plugin_complementary insd_plugin_console)
set(vm_missing "")
foreach(t IN LISTS vm_needs)
  if(NOT TARGET ${t})
    list(APPEND vm_missing ${t})
  endif()
endforeach()

# The whole VM run is one ctest case; the script prints one VMTEST line per case inside.
add_test(NAME test_vm_kernel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vm.sh
    --base ${CMAKE_BINARY_DIR}/vm/base --work ${CMAKE_BINARY_DIR}/vm/run
    --bin ${CMAKE_BINARY_DIR}/bin --plugins ${INSD_PLUGIN_OUTPUT_DIR}
    --missing "${vm_missing}")
set_tests_properties(test_vm_kernel PROPERTIES TIMEOUT 600 LABELS "vm;spawns")
