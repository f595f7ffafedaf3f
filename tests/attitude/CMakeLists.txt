insd_add_test(test_attitude
  SOURCES complementary_test.cpp euler_model_test.cpp mekf_test.cpp mekf_covariance_test.cpp
          seed_experiments_test.cpp complementary_physics_test.cpp attitude_adapter_test.cpp
  LIBS insd_attitude insd_attitude_adapter insd_eval)
insd_add_test(test_attitude_broad SOURCES broad_complementary_test.cpp broad_ekf_test.cpp
  LIBS insd_attitude insd_asl insd_eval LABELS accuracy)
insd_add_bench(bench_attitude SOURCES attitude_bench.cpp LIBS insd_attitude)

# The official VQF as the reference in bench_attitude (vqf/* benchmarks): a folder holding vqf.cpp
# and vqf.hpp (or a checkout of its repository, which has them in vqf/cpp/). Empty (default): not
# built. Its code is never part of insd: it is compiled from that folder, with its own flags.
set(INSD_VQF_DIR "" CACHE PATH "Folder with the official VQF's vqf.cpp/vqf.hpp, benchmarked by bench_attitude")
if(INSD_VQF_DIR AND TARGET bench_attitude)
  set(vqf_dir ${INSD_VQF_DIR}/vqf/cpp)
  if(EXISTS ${INSD_VQF_DIR}/vqf.cpp)
    set(vqf_dir ${INSD_VQF_DIR})
  elseif(NOT EXISTS ${vqf_dir}/vqf.cpp)
    message(FATAL_ERROR "INSD_VQF_DIR=${INSD_VQF_DIR}: no vqf.cpp there nor in vqf/cpp/")
  endif()
  add_library(vqf_reference STATIC ${vqf_dir}/vqf.cpp)
  target_include_directories(vqf_reference SYSTEM PUBLIC ${vqf_dir})
  target_compile_options(vqf_reference PRIVATE -w)
  target_sources(bench_attitude PRIVATE attitude_bench_vqf.cpp)
  target_link_libraries(bench_attitude PRIVATE vqf_reference)
endif()
