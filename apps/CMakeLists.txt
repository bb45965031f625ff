file(GLOB PLENSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
add_executable(plensim ${PLENSIM_APP_SOURCES})
target_link_libraries(plensim PRIVATE plensim_model plensim_kernels CLI11::CLI11 plensim_flags)
target_compile_definitions(plensim PRIVATE PLENSIM_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs")
