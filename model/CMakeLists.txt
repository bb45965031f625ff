# SystemC modules of the ZCU102 platform and the Plen-Module: how the hardware schedules it.
file(GLOB_RECURSE PLENSIM_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plensim_model STATIC ${PLENSIM_MODEL_SOURCES})
target_link_libraries(plensim_model PUBLIC plensim_kernels plensim_tlm plensim_systemc plensim_flags)
add_dependencies(plensim_model plensim_source_fingerprint)   # plen_system.cpp reports it
