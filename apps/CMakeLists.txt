# Process set-up shared by the plensim CLI and the benchmarks (apps/runtime/).
add_library(plensim_runtime STATIC runtime/allocator_tuning.cpp runtime/interrupt_cleanup.cpp runtime/memory_budget.cpp)
target_include_directories(plensim_runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(plensim_runtime PRIVATE plensim_flags)
# The sc_main libsystemc refers to, for every program that links SystemC (an object, so it is always linked).
add_library(plensim_sc_main_stub OBJECT runtime/sc_main_stub.cpp)

# The sweep library (spec, runner, results, report, identity, directory lock): pure functions the
# sweep tests link too, so it is compiled once.
file(GLOB PLENSIM_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
add_library(plensim_sweep STATIC ${PLENSIM_SWEEP_SOURCES})
target_link_libraries(plensim_sweep PUBLIC plensim_kernels plensim_runtime plensim_flags)

file(GLOB PLENSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(plensim ${PLENSIM_APP_SOURCES} $<TARGET_OBJECTS:plensim_sc_main_stub>)
target_link_libraries(plensim PRIVATE plensim_sweep plensim_model plensim_kernels plensim_runtime CLI11::CLI11 plensim_flags)
# CLI11 and nlohmann/json take longer to parse than most of the commands take to compile
# (CLI11 alone ~5 s a file); parsed once for the target.
target_precompile_headers(plensim PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <filesystem> <string> <vector>)
target_compile_definitions(plensim PRIVATE PLENSIM_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
                           PLENSIM_VERSION="${PROJECT_VERSION}")
add_dependencies(plensim plensim_source_fingerprint)   # commands.cpp and sweep_command.cpp include it

# `cmake --install build --prefix P`: P/bin/plensim and P/share/plensim/configs, which the installed
# binary finds relative to itself (apps/config_dir.cpp), so it runs without the source tree.
include(GNUInstallDirs)
set(PLENSIM_INSTALL_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/plensim/configs)
file(RELATIVE_PATH PLENSIM_INSTALLED_CONFIGS_FROM_BINDIR ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${PLENSIM_INSTALL_CONFIG_DIR})
target_compile_definitions(plensim PRIVATE PLENSIM_INSTALLED_CONFIGS_FROM_BINDIR="${PLENSIM_INSTALLED_CONFIGS_FROM_BINDIR}")
install(TARGETS plensim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/configs/ DESTINATION ${PLENSIM_INSTALL_CONFIG_DIR})
