file(GLOB PLENSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${PLENSIM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # Every program that links SystemC needs the sc_main libsystemc refers to; a Release link drops
  # the unused libsystemc of the kernel benchmark, a sanitizer build does not.
  add_executable(${name} ${src} $<TARGET_OBJECTS:plensim_sc_main_stub>)
  target_link_libraries(${name} PRIVATE plensim_model plensim_kernels plensim_runtime benchmark::benchmark CLI11::CLI11 plensim_flags)
endforeach()
target_compile_definitions(bench_sim_speed PRIVATE PLENSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_definitions(bench_hp_bandwidth PRIVATE PLENSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
