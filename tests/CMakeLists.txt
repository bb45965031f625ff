find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(plensim_catch_main OBJECT catch_main.cpp)
target_link_libraries(plensim_catch_main PUBLIC Catch2::Catch2)

# Kernel tests: no SystemC.
file(GLOB KERNEL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cpp)
add_executable(plensim_kernel_tests ${KERNEL_TESTS} $<TARGET_OBJECTS:plensim_catch_main>)
target_link_libraries(plensim_kernel_tests PRIVATE plensim_kernels Catch2::Catch2 plensim_flags)
target_compile_definitions(plensim_kernel_tests PRIVATE PLENSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# -w NoAssertions: a test case that checks nothing fails instead of passing.
catch_discover_tests(plensim_kernel_tests EXTRA_ARGS -w NoAssertions)

# Model tests: every test case runs in its own process (SystemC elaborates once per process).
file(GLOB_RECURSE MODEL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
if(MODEL_TESTS)
  add_executable(plensim_model_tests ${MODEL_TESTS} $<TARGET_OBJECTS:plensim_sc_main_stub> $<TARGET_OBJECTS:plensim_catch_main>)
  target_link_libraries(plensim_model_tests PRIVATE plensim_model Catch2::Catch2 plensim_flags)
  target_compile_definitions(plensim_model_tests PRIVATE PLENSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(plensim_model_tests EXTRA_ARGS -w NoAssertions PROPERTIES ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)
endif()

# CLI tests run the real executable.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(CLI_TESTS)
  add_executable(plensim_cli_tests ${CLI_TESTS} $<TARGET_OBJECTS:plensim_catch_main>)
  target_link_libraries(plensim_cli_tests PRIVATE plensim_kernels Catch2::Catch2 plensim_flags)
  target_compile_definitions(plensim_cli_tests PRIVATE PLENSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             PLENSIM_EXE="$<TARGET_FILE:plensim>" PLENSIM_BUILD_DIR="${CMAKE_BINARY_DIR}"
                             PLENSIM_CMAKE_COMMAND="${CMAKE_COMMAND}")
  add_dependencies(plensim_cli_tests plensim)
  catch_discover_tests(plensim_cli_tests EXTRA_ARGS -w NoAssertions PROPERTIES ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)
endif()

# Sweep tests: the sweep library as pure functions, and the real executable for sweep/merge.
file(GLOB SWEEP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
if(SWEEP_TESTS)
  add_executable(plensim_sweep_tests ${SWEEP_TESTS} $<TARGET_OBJECTS:plensim_catch_main>)
  target_link_libraries(plensim_sweep_tests PRIVATE plensim_sweep plensim_kernels Catch2::Catch2 plensim_flags)
  target_compile_definitions(plensim_sweep_tests PRIVATE PLENSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             PLENSIM_EXE="$<TARGET_FILE:plensim>")
  add_dependencies(plensim_sweep_tests plensim)
  catch_discover_tests(plensim_sweep_tests EXTRA_ARGS -w NoAssertions PROPERTIES ENVIRONMENT SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1)
endif()

# Every test case reaches ctest under its full name (see check_test_names.cmake).
set(PLENSIM_TEST_BINARIES $<TARGET_FILE:plensim_kernel_tests>)
foreach(t plensim_model_tests plensim_cli_tests plensim_sweep_tests)
  if(TARGET ${t})
    list(APPEND PLENSIM_TEST_BINARIES $<TARGET_FILE:${t}>)
  endif()
endforeach()
add_test(NAME "Every Catch test name can be run by ctest: no semicolon and no leading --"
         COMMAND ${CMAKE_COMMAND} "-DBINARIES=${PLENSIM_TEST_BINARIES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)
