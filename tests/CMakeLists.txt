# One GoogleTest executable per component folder; every *.cpp in the folder joins it.
set(TRAJFUSE_TEST_OPT "-O1" CACHE STRING "Optimisation of the test executables' own code in Release builds")
find_package(GTest REQUIRED)
include(GoogleTest)

# A few large GoogleTest executables (each link costs build time), each made of
# the test folders that mirror the library folders:
#   trajfuse_test_suite(<name> DIRS <test folders...> LIBS <libraries...>)
function(trajfuse_test_suite name)
  cmake_parse_arguments(ARG "" "" "DIRS;LIBS" ${ARGN})
  set(sources "")
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${dir_sources})
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.cpp)
  # Unity-built like everything else when CMAKE_UNITY_BUILD is on (the Makefile's
  # builds): a test file's file-local helpers share a translation unit with
  # other test files, so they need names of their own (tests/README.md).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The tests' own code at -O1 in an optimised build: it runs for seconds in
  # all, and -O3 code generation of its unity batches was a third of the
  # build (bench/README.md "Build time"). The libraries it tests stay -O3.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:${TRAJFUSE_TEST_OPT}>)
  trajfuse_precompile(${name} <gtest/gtest.h>)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main
    yaml-cpp trajfuse_warnings)
  target_compile_definitions(${name} PRIVATE
    TRAJFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRAJFUSE_BINARY_DIR="${CMAKE_BINARY_DIR}"
    TRAJFUSE_CLI="$<TARGET_FILE:trajfuse>")
  add_dependencies(${name} trajfuse)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

trajfuse_test_suite(test_predictor DIRS predictor LIBS trajfuse_predictor)
# These two replace the global allocation functions (operator new / malloc) to
# count allocations; inside a batch GCC would inline the replacements into
# other files' code and warn on new/free pairs that are in fact matched.
# At -O1 (TRAJFUSE_TEST_OPT) GCC 12 also sees the replacement operator delete's
# free() next to a `new` it does not know is the replacement's malloc, and
# warns of a mismatch that is not one.
set_source_files_properties(predictor/test_allocation_free.cpp predictor/test_fusion_allocation.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
# hostile/: the real CLI on spoiled files (issue 17), each case under `timeout 20`.
trajfuse_test_suite(test_eval DIRS common formats eval apps hostile LIBS trajfuse_eval)
if(TRAJFUSE_WITH_SUMO)
  trajfuse_test_suite(test_sim DIRS scenario sim closedloop studies
    LIBS trajfuse_studies trajfuse_closedloop_sumo trajfuse_sim)
  # A sweep as a Slurm job array on a one-node cluster the script starts and
  # stops itself (needs slurm-wlm and munge: scripts/install-deps.sh).
  foreach(mode complete failed-shard)
    add_test(NAME slurm_sweep_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_sweep.sh
      $<TARGET_FILE:trajfuse> ${PROJECT_SOURCE_DIR} ${mode})
    set_tests_properties(slurm_sweep_${mode} PROPERTIES TIMEOUT 420
      ENVIRONMENT "TRAJFUSE_CACHE_DIR=${CMAKE_BINARY_DIR}/sim-test-cache")
  endforeach()
endif()

# Tests in Debian's python3 (numpy): a second language checking the numbers.
file(GLOB TRAJFUSE_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
if(TRAJFUSE_PY_TESTS)
  # The bindings tests need the built module: they run as python_bindings below.
  file(GLOB TRAJFUSE_BINDINGS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bindings*.py)
  list(TRANSFORM TRAJFUSE_BINDINGS_TESTS PREPEND --ignore= OUTPUT_VARIABLE TRAJFUSE_BINDINGS_IGNORES)
  add_test(NAME python_tests COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python
    ${TRAJFUSE_BINDINGS_IGNORES})
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "TRAJFUSE_CLI=$<TARGET_FILE:trajfuse>;TRAJFUSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 600)
endif()

# The Python module against the CLI; registered only when the module is built,
# so a build without it has no such test rather than a silently skipped one.
if(TARGET trajfuse_python)
  file(GLOB TRAJFUSE_BINDINGS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bindings*.py)
  add_test(NAME python_bindings COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${TRAJFUSE_BINDINGS_TESTS})
  set_tests_properties(python_bindings PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:trajfuse_python>;TRAJFUSE_CLI=$<TARGET_FILE:trajfuse>;TRAJFUSE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
  # The same module installed by `cmake --install` and imported from the install tree.
  add_test(NAME install_python COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install_python.sh
    ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_python ${Python3_EXECUTABLE})
  set_tests_properties(install_python PROPERTIES TIMEOUT 300)
endif()

# The installed CMake package, used by a separate consumer project (tests/install).
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
  ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_consumer ${CMAKE_CXX_COMPILER})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
