# Google Benchmark programs, one per file: bench_<name>.cpp -> bench_<name>.
find_package(benchmark REQUIRED)
file(GLOB TRAJFUSE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${TRAJFUSE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE trajfuse_predictor trajfuse_eval benchmark::benchmark
    Threads::Threads trajfuse_warnings)
  if(TRAJFUSE_WITH_SUMO AND name MATCHES "^bench_sim")
    target_link_libraries(${name} PRIVATE trajfuse_sim)
  endif()
  target_compile_definitions(${name} PRIVATE TRAJFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRAJFUSE_CLI="$<TARGET_FILE:trajfuse>")
  # One file each: the programs share one precompiled header instead of one each.
  if(TRAJFUSE_PCH)
    if(NOT TRAJFUSE_BENCH_PCH)
      set(TRAJFUSE_BENCH_PCH ${name})
      trajfuse_precompile(${name} <benchmark/benchmark.h>)
    else()
      target_precompile_headers(${name} REUSE_FROM ${TRAJFUSE_BENCH_PCH})
    endif()
  endif()
endforeach()
