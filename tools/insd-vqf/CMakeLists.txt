# insd-vqf: the official VQF (not part of insd) run over a data set's imu0/ and mag0/, the
# reference of insd-accuracy's seed table. Built only with -DINSD_VQF_DIR=<folder with vqf.cpp>
# (cmake/InsdVqfReference.cmake).
include(${CMAKE_SOURCE_DIR}/cmake/InsdVqfReference.cmake)
if(INSD_CONCURRENCY_ONLY OR NOT TARGET vqf_reference)
  return()
endif()
insd_add_tool(insd-vqf SOURCES main.cpp LIBS insd_asl insd_navmath vqf_reference)
