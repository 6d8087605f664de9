# The predictor library: value types, EKF candidates, fusion, baselines, config.
# Never links libsumo, so it can live in a vehicle stack or a Python module.
file(GLOB TRAJFUSE_PREDICTOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trajfuse_predictor ${TRAJFUSE_PREDICTOR_SOURCES})
target_include_directories(trajfuse_predictor PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(trajfuse_predictor
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE trajfuse_warnings zstd::libzstd_shared)
set_target_properties(trajfuse_predictor PROPERTIES POSITION_INDEPENDENT_CODE ON)
trajfuse_precompile(trajfuse_predictor)

# Installed as trajfuse::predictor (package config: top-level CMakeLists.txt).
# Headers keep the repository layout, so `#include "predictor/..."` works the same.
include(GNUInstallDirs)
set_target_properties(trajfuse_predictor PROPERTIES EXPORT_NAME predictor)
install(TARGETS trajfuse_predictor EXPORT trajfuseTargets COMPONENT trajfuse_predictor
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB TRAJFUSE_PREDICTOR_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
install(FILES ${TRAJFUSE_PREDICTOR_HEADERS} ${CMAKE_BINARY_DIR}/generated/predictor/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/predictor COMPONENT trajfuse_predictor)
