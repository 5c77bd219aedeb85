# pmfrag_add_test(NAME SOURCES... LIBS... [PREFIX p] [TIMEOUT s]): one GoogleTest executable,
# discovered by ctest; PREFIX is prepended to every discovered test name (so `ctest -R p`
# selects them); TIMEOUT (seconds) overrides ctest's --timeout for its tests.
include(GoogleTest)
function(pmfrag_add_test name)
  cmake_parse_arguments(ARG "" "PREFIX;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} pmfrag_options GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PMFRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PMFRAG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    # Scratch files of the tests: inside this build tree, so two builds (release, portable,
    # a CI clone) testing at the same time never share them.
    PMFRAG_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/test_scratch")
  set(_timeout)
  if(ARG_TIMEOUT)
    set(_timeout TIMEOUT ${ARG_TIMEOUT})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${ARG_PREFIX}"
                       PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" ${_timeout})
endfunction()
