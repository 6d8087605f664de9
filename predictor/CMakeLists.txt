# The predictor library: value types, EKF candidates, fusion, baselines, config.
# Never links libsumo, so it can live in a vehicle stack or a Python module.
file(GLOB TRAJFUSE_PREDICTOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trajfuse_predictor ${TRAJFUSE_PREDICTOR_SOURCES})
target_include_directories(trajfuse_predictor PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(trajfuse_predictor
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE trajfuse_warnings)
set_target_properties(trajfuse_predictor PROPERTIES POSITION_INDEPENDENT_CODE ON)
