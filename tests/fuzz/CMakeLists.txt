# libFuzzer targets (tests/fuzz/README.md): one executable per reader family,
# built only in a clang build with -DTRAJFUSE_FUZZ=ON (`make fuzz`), where
# every library is instrumented for coverage, ASan and UBSan.
set(TRAJFUSE_FUZZ_TARGETS fuzz_samples fuzz_predictions fuzz_checkpoints fuzz_configs fuzz_tracks_csv fuzz_nuscenes)
foreach(target IN LISTS TRAJFUSE_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE TRAJFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE trajfuse_studies trajfuse_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_sources(fuzz_nuscenes PRIVATE ${PROJECT_SOURCE_DIR}/tests/formats/nuscenes_fixture.cpp)
add_custom_target(fuzz_targets DEPENDS ${TRAJFUSE_FUZZ_TARGETS})
