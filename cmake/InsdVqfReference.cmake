# The official VQF (Laidig & Seel; never part of insd) as the target vqf_reference, when the cache
# variable INSD_VQF_DIR names a folder holding vqf.cpp and vqf.hpp (or a checkout of its
# repository, which has them in vqf/cpp/). Empty (default): no target. Its code is compiled from
# that folder with its own flags. Used by bench_attitude (tests/attitude) and insd-vqf (tools/).
include_guard(GLOBAL)
set(INSD_VQF_DIR "" CACHE PATH "Folder with the official VQF's vqf.cpp/vqf.hpp (bench_attitude, insd-vqf)")
if(INSD_VQF_DIR)
  set(vqf_dir ${INSD_VQF_DIR}/vqf/cpp)
  if(EXISTS ${INSD_VQF_DIR}/vqf.cpp)
    set(vqf_dir ${INSD_VQF_DIR})
  elseif(NOT EXISTS ${vqf_dir}/vqf.cpp)
    message(FATAL_ERROR "INSD_VQF_DIR=${INSD_VQF_DIR}: no vqf.cpp there nor in vqf/cpp/")
  endif()
  add_library(vqf_reference STATIC ${vqf_dir}/vqf.cpp)
  target_include_directories(vqf_reference SYSTEM PUBLIC ${vqf_dir})
  target_compile_options(vqf_reference PRIVATE -w)
endif()
