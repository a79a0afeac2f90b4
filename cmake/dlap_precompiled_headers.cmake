# Precompiled headers (DLAP_PRECOMPILED_HEADERS, ON): cmake/precompiled.h (CGAL's kernel and
# Surface_mesh, Eigen) is compiled once for the library, once for the tool and the
# experiments, once for the tests, examples and benchmarks, instead of once per source file.
# Only dlap's own build uses them; nothing is installed or exported.
option(DLAP_PRECOMPILED_HEADERS "Precompile the CGAL and Eigen headers of dlap's own targets" ON)

# Gives `target` its own precompiled header: cmake/precompiled.h and, optionally, more headers.
function(dlap_precompile target)
  if(DLAP_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${PROJECT_SOURCE_DIR}/cmake/precompiled.h ${ARGN})
  endif()
endfunction()

# `target` uses the precompiled header of `from` (same compiler flags: GCC ignores a header
# compiled with other flags and parses the sources as usual).
function(dlap_reuse_precompiled target from)
  if(DLAP_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} REUSE_FROM ${from})
  endif()
endfunction()
