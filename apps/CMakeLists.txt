# The trajfuse command line: one file per subcommand, main.cpp registers them.
file(GLOB TRAJFUSE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(trajfuse ${TRAJFUSE_APP_SOURCES})
trajfuse_precompile(trajfuse <CLI/CLI.hpp>)
target_link_libraries(trajfuse PRIVATE trajfuse_predictor trajfuse_eval trajfuse_studies CLI11::CLI11
  yaml-cpp Threads::Threads trajfuse_warnings)
if(TRAJFUSE_WITH_SUMO)
  target_link_libraries(trajfuse PRIVATE trajfuse_sim trajfuse_closedloop_sumo)
  target_compile_definitions(trajfuse PRIVATE TRAJFUSE_WITH_SUMO=1)
endif()
