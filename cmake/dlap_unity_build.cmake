# Unity builds (DLAP_UNITY_BUILD, ON): the sources of each of dlap's own targets are compiled in
# batches of a few files, one translation unit a batch, so that the headers they share (CGAL,
# Eigen, GoogleTest, dlap's own templates) are parsed, instantiated and optimised once a batch
# instead of once a file: a clean build takes about a third less CPU (doc/benchmarks.md,
# "Clean-build time"). Off, every file is compiled alone (each must stay self-contained, as
# they are: no file relies on another's includes). Only dlap's own build uses it.
option(DLAP_UNITY_BUILD "Compile dlap's own sources in batches (CMake's UNITY_BUILD)" ON)

# Compiles `target` in batches of at most `batch` sources.
function(dlap_unity_build target batch)
  if(DLAP_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
endfunction()
