# Sets TRAJFUSE_PYTHON_AVAILABLE: ON when pybind11, the Python 3 headers and
# numpy are all installed, so the bindings build by default where they can.
# Debian's interpreter is preferred: the pyenv python3 often first on PATH has
# no numpy, and a module built for one interpreter does not import in another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter for the trajfuse module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(TRAJFUSE_PYTHON_AVAILABLE OFF)
if(Python3_FOUND AND pybind11_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
    RESULT_VARIABLE _trajfuse_numpy_missing OUTPUT_QUIET ERROR_QUIET)
  if(_trajfuse_numpy_missing EQUAL 0)
    set(TRAJFUSE_PYTHON_AVAILABLE ON)
  endif()
endif()
