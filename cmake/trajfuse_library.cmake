# trajfuse_library(<name> [SOURCES f.cpp ...] [EXCLUDE f.cpp ...] PUBLIC <deps...>)
# One static library per folder: every *.cpp of the calling folder (or the
# SOURCES given), the warning set privately, dependencies publicly. The folder
# graph and what may include what: docs/architecture.md, checked by
# cmake/check_layout.cmake.
function(trajfuse_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;EXCLUDE;PUBLIC" ${ARGN})
  if(ARG_SOURCES)
    set(sources ${ARG_SOURCES})
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  endif()
  foreach(x IN LISTS ARG_EXCLUDE)
    list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/${x})
  endforeach()
  add_library(${name} STATIC ${sources})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE trajfuse_warnings)
  trajfuse_precompile(${name})
endfunction()
