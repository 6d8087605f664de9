# Precompiled headers (issue #18, build time). nlohmann/json, Eigen, yaml-cpp,
# GoogleTest and above all CLI11 (header-only in Debian's 2.1: about 9 s of
# parsing per file that includes it) are parsed once per target instead of once
# per source file. Measured before and after: bench/README.md, "Build time".
# Only headers that every target already links against and that depend on no
# macro of ours; the sources keep their own includes, so a build with
# -DTRAJFUSE_PCH=OFF is the same code (and is what catches a missing include).
option(TRAJFUSE_PCH "Precompile the heavy third-party and standard headers per target" ON)

set(TRAJFUSE_PCH_HEADERS
  <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <functional>
  <map> <memory> <optional> <set> <span> <sstream> <string> <string_view> <vector>
  <Eigen/Core> <nlohmann/json.hpp> <yaml-cpp/yaml.h>)

# GCC 12 keeps the standard library's headers out of its middle-end bounds
# checks (-Warray-bounds, -Wstringop-overflow, -Wstringop-overread) only when
# they are parsed as text: from a precompiled header, its known false positives
# inside std::string (GCC bugs 105329, 105651) surface in our code's inlined
# string concatenations. These three are therefore off in a PCH build; the
# ASan/UBSan build (README) checks bounds at run time, and -DTRAJFUSE_PCH=OFF
# builds with them on.
if(TRAJFUSE_PCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(trajfuse_warnings INTERFACE -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread)
endif()

# trajfuse_precompile(<target> [extra headers...])
function(trajfuse_precompile target)
  if(TRAJFUSE_PCH)
    target_precompile_headers(${target} PRIVATE ${TRAJFUSE_PCH_HEADERS} ${ARGN})
  endif()
endfunction()
