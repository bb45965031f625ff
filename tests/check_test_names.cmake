# Fails when a Catch test name would not survive catch_discover_tests: a ';' splits the CMake list,
# so ctest would run a truncated name that matches no test case and pass without running anything
# (two test cases went unrun that way until 2026-12-12); a leading "--" reads as an option.
# Usage: cmake -DBINARIES="a;b" -P check_test_names.cmake
foreach(binary IN LISTS BINARIES)
  # Catch v2 exits with the number of test cases listed, so the output is what counts.
  execute_process(COMMAND ${binary} --list-test-names-only OUTPUT_VARIABLE names)
  if(names STREQUAL "")
    message(FATAL_ERROR "${binary} --list-test-names-only listed no test cases")
  endif()
  string(REPLACE ";" "<SEMICOLON>" names "${names}")
  string(REPLACE "\n" ";" lines "${names}")
  foreach(name IN LISTS lines)
    if(name MATCHES "<SEMICOLON>" OR name MATCHES "^--")
      string(REPLACE "<SEMICOLON>" ";" shown "${name}")
      message(FATAL_ERROR "${binary}: test name '${shown}' contains ';' or starts with '--'; ctest cannot run it")
    endif()
  endforeach()
endforeach()
