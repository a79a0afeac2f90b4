# libFuzzer programs, one per reader (see fuzz/fuzz_targets.h and doc/reliability.md).
# Configured by -DDLAP_BUILD_FUZZERS=ON with clang; scripts/fuzz.sh does it all.
#
# The readers are compiled a second time, into dlap_fuzz_readers, with coverage
# instrumentation (-fsanitize=fuzzer-no-link) and ASan + UBSan, so that the dlap library
# itself and everything else in the build stay as they are.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DLAP_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(scripts/fuzz.sh does)")
endif()

set(DLAP_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzzer runs for the 'fuzz' target")
set(DLAP_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
set(DLAP_FUZZ_TARGETS vol longvol raw off ply obj formula nii niigz nrrd mha tif inr inrgz hdr hdf5)

# The sources of the readers and what they use (no point-set normals, no output), and the
# targets themselves (fuzz_entry.cpp); each program only adds its LLVMFuzzerTestOneInput.
file(GLOB DLAP_FUZZ_READER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
list(FILTER DLAP_FUZZ_READER_SOURCES EXCLUDE REGEX "/src/io/(itk_reader|mesh_output|slab_ply)\\.cpp$")
set(DLAP_FUZZ_SOURCES
  ${DLAP_FUZZ_READER_SOURCES}
  ${PROJECT_SOURCE_DIR}/src/shapes/formula.cpp
  ${PROJECT_SOURCE_DIR}/src/shapes/implicit_shapes.cpp
  ${PROJECT_SOURCE_DIR}/src/support/printable.cpp
  ${PROJECT_SOURCE_DIR}/src/support/resources.cpp
  fuzz_entry.cpp)
add_library(dlap_fuzz_readers STATIC ${DLAP_FUZZ_SOURCES})
target_include_directories(dlap_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(dlap_fuzz_readers PUBLIC cxx_std_17)
target_link_libraries(dlap_fuzz_readers PUBLIC CGAL::CGAL CGAL::CGAL_ImageIO Eigen3::Eigen ${DLAP_TBB_TARGET}
                                        PRIVATE ZLIB::ZLIB muparser::muparser ${DLAP_IMAGE_LIBRARIES})
target_include_directories(dlap_fuzz_readers SYSTEM PRIVATE ${DLAP_IMAGE_INCLUDE_DIRS})
target_compile_options(dlap_fuzz_readers PRIVATE -Wall -Wextra ${DLAP_FUZZ_FLAGS})

set(DLAP_FUZZ_PROGRAMS)
foreach(target ${DLAP_FUZZ_TARGETS})
  add_executable(fuzz_${target} fuzz_target.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE DLAP_FUZZ_TARGET="${target}")
  target_compile_options(fuzz_${target} PRIVATE -Wall -Wextra ${DLAP_FUZZ_FLAGS})
  target_link_libraries(fuzz_${target} PRIVATE dlap_fuzz_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  list(APPEND DLAP_FUZZ_PROGRAMS fuzz_${target})
endforeach()

# `cmake --build build-fuzz --target fuzz`: runs each fuzzer DLAP_FUZZ_SECONDS seconds on its
# corpus (new inputs go to build-fuzz/corpus/<target>, crashes to build-fuzz/artifacts/<target>).
add_custom_target(fuzz
  COMMAND ${CMAKE_COMMAND} -E env DLAP_FUZZ_SECONDS=${DLAP_FUZZ_SECONDS}
          bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --run-only ${CMAKE_BINARY_DIR}
  DEPENDS ${DLAP_FUZZ_PROGRAMS}
  USES_TERMINAL
  COMMENT "Running the fuzzers (${DLAP_FUZZ_SECONDS} s each)")
