# The `trajfuse` Python module: numpy arrays in, numpy arrays out, over the same
# trajfuse_predictor library the CLI uses. Output: ${CMAKE_BINARY_DIR}/python, so
# PYTHONPATH=<build>/python imports it; installed under TRAJFUSE_PYTHON_INSTALL_DIR.
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

file(GLOB TRAJFUSE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no LTO or stripping, so the module builds as fast as the rest.
pybind11_add_module(trajfuse_python MODULE NO_EXTRAS ${TRAJFUSE_PYTHON_SOURCES})
target_include_directories(trajfuse_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(trajfuse_python PRIVATE trajfuse_predictor trajfuse_warnings)
trajfuse_precompile(trajfuse_python <pybind11/pybind11.h> <pybind11/numpy.h>)
set_target_properties(trajfuse_python PROPERTIES
  OUTPUT_NAME trajfuse
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

include(GNUInstallDirs)
set(TRAJFUSE_PYTHON_INSTALL_DIR
  ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
  CACHE STRING "Where `cmake --install` puts the trajfuse module, relative to the prefix")
install(TARGETS trajfuse_python LIBRARY DESTINATION ${TRAJFUSE_PYTHON_INSTALL_DIR}
  COMPONENT trajfuse_python)
