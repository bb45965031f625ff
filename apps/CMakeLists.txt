# Process set-up shared by the plensim CLI and the benchmarks (apps/runtime/).
add_library(plensim_runtime STATIC runtime/allocator_tuning.cpp)
target_include_directories(plensim_runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(plensim_runtime PRIVATE plensim_flags)
# The sc_main libsystemc refers to, for every program that links SystemC (an object, so it is always linked).
add_library(plensim_sc_main_stub OBJECT runtime/sc_main_stub.cpp)

file(GLOB PLENSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
add_executable(plensim ${PLENSIM_APP_SOURCES} $<TARGET_OBJECTS:plensim_sc_main_stub>)
target_link_libraries(plensim PRIVATE plensim_model plensim_kernels plensim_runtime CLI11::CLI11 plensim_flags)
target_compile_definitions(plensim PRIVATE PLENSIM_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
                           PLENSIM_VERSION="${PROJECT_VERSION}")
add_dependencies(plensim plensim_source_fingerprint)   # commands.cpp and sweep_command.cpp include it
