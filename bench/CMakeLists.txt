# Google Benchmark programs; results, machine and commands in doc/benchmarks.md.
file(GLOB DLAP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${DLAP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dlap benchmark::benchmark)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  dlap_use_cpu_flags(${name})
endforeach()
