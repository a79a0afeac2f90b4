# DLAP_USE_AVX2 (opt-in, OFF by default): compile dlap and its own programs for x86-64-v3.
#
# Off, the library is built for the compiler's default target (x86-64: SSE2) and runs on any
# x86-64 CPU. On, L_h's Eigen GEMM passes use AVX2/FMA (faster: doc/benchmarks.md),
# and the installed library then needs such a CPU. The flags are never global: they go to the
# targets passed to dlap_use_cpu_flags() (the library, the tool, the tests, the examples, the
# benchmarks), not to a project that includes dlap with add_subdirectory or find_package.
#
# What does reach those projects, through dlap's usage requirements, is Eigen's alignment:
# Eigen aligns to 32 bytes under AVX and 16 without, and uses a different allocator for each,
# so an Eigen matrix allocated inside libdlap and freed in a consumer compiled without AVX
# would crash. EIGEN_MAX_ALIGN_BYTES=32 on both sides keeps them compatible (Eigen's
# documented way to mix SSE and AVX code); it changes no result.
option(DLAP_USE_AVX2 "Compile dlap and its programs for x86-64-v3 (AVX2, FMA); the library then needs such a CPU" OFF)

set(DLAP_CPU_FLAGS "")
if(DLAP_USE_AVX2)
  if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    message(FATAL_ERROR "DLAP_USE_AVX2 needs an x86-64 target, not ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=x86-64-v3 DLAP_HAS_X86_64_V3_FLAG)
  if(NOT DLAP_HAS_X86_64_V3_FLAG)
    message(FATAL_ERROR "DLAP_USE_AVX2: the compiler does not accept -march=x86-64-v3 (GCC >= 11, clang >= 12)")
  endif()
  # No implicit contraction into FMA: scalar results stay bit-identical to the IEEE
  # expression (Eigen's kernels still use FMA instructions explicitly).
  set(DLAP_CPU_FLAGS -march=x86-64-v3 -ffp-contract=off)
  message(STATUS "dlap: compiling for x86-64-v3 (AVX2, FMA): the programs built need such a CPU")
endif()

# Adds the CPU flags of DLAP_USE_AVX2 to `target` (one of dlap's own).
function(dlap_use_cpu_flags target)
  if(DLAP_CPU_FLAGS)
    target_compile_options(${target} PRIVATE ${DLAP_CPU_FLAGS})
  endif()
endfunction()
