cmake_minimum_required(VERSION 3.25)
project(plensim VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PLENSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PLENSIM_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(PLENSIM_BUILD_TESTS "Build the Catch2 tests" ON)
option(PLENSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(TIFF REQUIRED)
find_package(Threads REQUIRED)

# Project-wide flags for our own targets only (warnings as errors).
add_library(plensim_flags INTERFACE)
target_compile_options(plensim_flags INTERFACE -Wall -Wextra -Wpedantic -Werror -ffp-contract=off)
# -ffp-contract=off: no fused multiply-add contraction, so results do not depend on the CPU the
# binary was built for (bit-identical depth maps and scenes across machines).
target_include_directories(plensim_flags INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
if(PLENSIM_NATIVE)
  target_compile_options(plensim_flags INTERFACE -march=native)
endif()
if(PLENSIM_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ (std::regex) under the
  # sanitizers' instrumentation; the warning stays on in the normal build.
  target_compile_options(plensim_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -Wno-maybe-uninitialized)
  target_link_options(plensim_flags INTERFACE -fsanitize=address,undefined)
endif()

# Debian's SystemC 2.3.4 is built as C++17; its ABI-check symbol must match.
add_library(plensim_systemc INTERFACE)
target_compile_definitions(plensim_systemc INTERFACE SC_CPLUSPLUS=201703L SC_INCLUDE_DYNAMIC_PROCESSES)
target_link_libraries(plensim_systemc INTERFACE PkgConfig::SYSTEMC)

# Fingerprints of the sources (cmake/source_fingerprint.cmake), regenerated on every build: a cached
# functional result or a resumed sweep is reused only if it was computed by the same code.
set(PLENSIM_FINGERPRINTED_DIRS kernels tlm model apps)   # the model's code; kernels/ alone is the algorithm
set(PLENSIM_FINGERPRINT_GLOBS "")
foreach(dir IN LISTS PLENSIM_FINGERPRINTED_DIRS)
  list(APPEND PLENSIM_FINGERPRINT_GLOBS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
endforeach()
file(GLOB_RECURSE PLENSIM_FINGERPRINTED_SOURCES CONFIGURE_DEPENDS ${PLENSIM_FINGERPRINT_GLOBS})
set(PLENSIM_FINGERPRINT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/plensim_source_fingerprint.h)
# The header is a byproduct, so that the generator knows a build rewrote it: the objects that
# include it are then rebuilt in the same build, not in the next one.
add_custom_command(OUTPUT ${PLENSIM_FINGERPRINT_HEADER}.stamp
                   BYPRODUCTS ${PLENSIM_FINGERPRINT_HEADER}
                   COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${PLENSIM_FINGERPRINT_HEADER}
                           "-DMODEL_DIRS=${PLENSIM_FINGERPRINTED_DIRS}"
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/source_fingerprint.cmake
                   COMMAND ${CMAKE_COMMAND} -E touch ${PLENSIM_FINGERPRINT_HEADER}.stamp
                   DEPENDS ${PLENSIM_FINGERPRINTED_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/source_fingerprint.cmake
                   COMMENT "Fingerprinting the sources"
                   VERBATIM)
add_custom_target(plensim_source_fingerprint DEPENDS ${PLENSIM_FINGERPRINT_HEADER}.stamp)
target_include_directories(plensim_flags INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_subdirectory(kernels)
add_subdirectory(tlm)
add_subdirectory(model)
add_subdirectory(apps)

if(PLENSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLENSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
