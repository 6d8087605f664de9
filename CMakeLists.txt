cmake_minimum_required(VERSION 3.25)
project(trajfuse VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRAJFUSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRAJFUSE_WERROR "Treat warnings as errors" ON)
option(TRAJFUSE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TRAJFUSE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TRAJFUSE_WITH_SUMO "Build the SUMO harness (sim/), needs libsumo" ON)
# libFuzzer targets of every reader (tests/fuzz/README.md, `make fuzz`): clang only.
option(TRAJFUSE_FUZZ "Build the libFuzzer targets (clang), every library instrumented" OFF)
# Python bindings (python/): on by default where pybind11, Python 3 headers and numpy are installed.
include(${CMAKE_CURRENT_SOURCE_DIR}/python/detect_python.cmake)
option(TRAJFUSE_PYTHON "Build the trajfuse Python module (pybind11)" ${TRAJFUSE_PYTHON_AVAILABLE})

# One place for the warning set, applied to every trajfuse target.
add_library(trajfuse_warnings INTERFACE)
target_compile_options(trajfuse_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion
  -Wno-sign-conversion
  # GCC 12 reports false -Wrestrict hits inside std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(TRAJFUSE_WERROR)
  target_compile_options(trajfuse_warnings INTERFACE -Werror)
endif()
if(TRAJFUSE_SANITIZE OR TRAJFUSE_FUZZ)
  target_compile_options(trajfuse_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(trajfuse_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(TRAJFUSE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRAJFUSE_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++): libFuzzer is clang's")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main only in tests/fuzz.
  target_compile_options(trajfuse_warnings INTERFACE -fsanitize=fuzzer-no-link
    -fno-sanitize-recover=undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Provenance compiled into the binary: version, commit, build type.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE TRAJFUSE_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TRAJFUSE_GIT_COMMIT)
  set(TRAJFUSE_GIT_COMMIT "unknown")
endif()
configure_file(predictor/version.hpp.in ${CMAKE_BINARY_DIR}/generated/predictor/version.hpp @ONLY)

# One folder and one library per subsystem; dependencies point one way
# (docs/architecture.md). Only sim/ and the SUMO half of closedloop/ link libsumo.
include(cmake/precompiled_headers.cmake)
include(cmake/trajfuse_library.cmake)
add_subdirectory(predictor)
add_subdirectory(common)
add_subdirectory(formats)
add_subdirectory(eval)
add_subdirectory(scenario)
if(TRAJFUSE_WITH_SUMO)
  set(SUMO_DIR /usr/share/sumo/cmake CACHE PATH "Where SUMOConfig.cmake lives (Debian package sumo)")
  find_package(SUMO CONFIG REQUIRED)
  add_subdirectory(sim)
endif()
add_subdirectory(closedloop)
add_subdirectory(studies)
add_subdirectory(apps)
# Fails the build when a file includes across a forbidden edge of the folder graph.
add_custom_target(trajfuse_check_layout ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layout.cmake
  COMMENT "Checking the include graph (docs/architecture.md)" VERBATIM)
if(TRAJFUSE_PYTHON)
  add_subdirectory(python)
endif()
# `cmake --install` puts trajfuse_predictor, its headers (predictor/CMakeLists.txt) and
# the package config in place: find_package(trajfuse) then link trajfuse::predictor.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(TRAJFUSE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/trajfuse)
# trajfuse_predictor links the warning set privately; a static library still lists it
# (as $<LINK_ONLY:>, so only its sanitizer link flags reach consumers), so it is exported too.
install(TARGETS trajfuse_warnings EXPORT trajfuseTargets COMPONENT trajfuse_predictor)
install(EXPORT trajfuseTargets NAMESPACE trajfuse:: DESTINATION ${TRAJFUSE_INSTALL_CMAKEDIR}
  COMPONENT trajfuse_predictor)
configure_package_config_file(cmake/trajfuseConfig.cmake.in
  ${CMAKE_BINARY_DIR}/generated/trajfuseConfig.cmake INSTALL_DESTINATION ${TRAJFUSE_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/trajfuseConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/trajfuseConfig.cmake
  ${CMAKE_BINARY_DIR}/generated/trajfuseConfigVersion.cmake
  DESTINATION ${TRAJFUSE_INSTALL_CMAKEDIR} COMPONENT trajfuse_predictor)

if(TRAJFUSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRAJFUSE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# The benchmark programs are not part of `all`: `make test` (CI) has no use for
# them, and they were a tenth of its build. `make bench` (target `benches`)
# builds and runs them.
if(TRAJFUSE_BUILD_BENCH)
  add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()
