find_package(Boost REQUIRED)
insd_add_bench(bench_ring SOURCES ring_bench.cpp LIBS insd_interfaces Boost::boost)
if(TARGET bench_ring)
  target_include_directories(bench_ring PRIVATE ${CMAKE_SOURCE_DIR}/runtime/core/include)
endif()
insd_add_bench(bench_cycle SOURCES cycle_bench.cpp LIBS insd_runtime)
# Starts the insd binary (make run's config and the 1 kHz load config) and reads its memory.
insd_add_bench(bench_footprint SOURCES footprint_bench.cpp LIBS insd_runtime)
if(TARGET bench_footprint)
  target_compile_definitions(bench_footprint PRIVATE INSD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(bench_footprint insd)
endif()
# The INS prediction's cost per IMU sample, and what a state more costs (dense propagation at sizes).
insd_add_bench(bench_ins SOURCES ins_bench.cpp LIBS insd_ins)
