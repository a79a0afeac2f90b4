find_package(GTest REQUIRED)
include(GoogleTest)

# Each test/test_*.cpp tests one header of include/dlap (test_cli*.cpp run the dlap tool itself;
# test_experiments.cpp checks experiments/). They are linked into one GoogleTest program per
# stage of the pipeline, each compiled as a unity build (cmake/dlap_unity_build.cmake: a batch
# of files is one translation unit, so the headers they share are compiled once a batch). CTest
# knows every test by its GoogleTest name (Suite.Test), whatever program holds it.
set(DLAP_TEST_PROGRAMS test_volumes test_surfaces test_operators test_applications test_cli)
set(test_volumes_FILES test_ambient_functions test_anisotropic_voxels test_bricks test_crafted_headers test_digitization
                       test_fuzz_regressions
                       test_ground_truth test_image_formats test_implicit_shapes test_mesh_input test_resampling
                       test_volume_io)
set(test_surfaces_FILES test_convergence test_corrected_curvature test_digital_surface test_jet_curvature test_local_scales test_surface_walk
                        test_mean_curvature test_normal_estimation test_scale_rules test_surface_functions
                        test_voronoi_covariance)
set(test_operators_FILES test_banded_rows test_classical_laplacians test_gaussian_sums test_generic_mesh_functions
                         test_heat_laplacian test_polygonal_laplacians test_rloc_laplacian test_sheet_heat_laplacian)
set(test_applications_FILES test_experiments test_geodesics test_heat_diffusion test_spectrum)
file(GLOB test_cli_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_cli*.cpp)
list(TRANSFORM test_cli_FILES REPLACE "\\.cpp$" "")

# Every file in exactly one program (a new test file must be listed above).
file(GLOB DLAP_TEST_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
set(DLAP_LISTED_TESTS test_itk_reader)
foreach(program ${DLAP_TEST_PROGRAMS})
  list(APPEND DLAP_LISTED_TESTS ${${program}_FILES})
endforeach()
foreach(src ${DLAP_TEST_SOURCES})
  string(REGEX REPLACE "\\.cpp$" "" name ${src})
  if(NOT name IN_LIST DLAP_LISTED_TESTS)
    message(FATAL_ERROR "test/${src} belongs to no test program: add it to one in test/CMakeLists.txt")
  endif()
endforeach()
if(NOT TARGET dlap_cli OR NOT TARGET dlap_experiments)  # DLAP_BUILD_APPS=OFF
  list(REMOVE_ITEM DLAP_TEST_PROGRAMS test_cli)
  list(REMOVE_ITEM test_applications_FILES test_experiments)
endif()

# One precompiled header for every test program (cmake/precompiled.h and GoogleTest), on an
# empty anchor target with the tests' flags.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/precompiled_anchor.cpp "")
add_library(dlap_test_precompiled OBJECT ${CMAKE_CURRENT_BINARY_DIR}/precompiled_anchor.cpp)
target_link_libraries(dlap_test_precompiled PRIVATE dlap GTest::gtest)
target_compile_options(dlap_test_precompiled PRIVATE -Wall -Wextra)
dlap_use_cpu_flags(dlap_test_precompiled)
dlap_precompile(dlap_test_precompiled <gtest/gtest.h>)

# A test program of `files` (names without .cpp).
function(dlap_test_program name)
  list(TRANSFORM ARGN APPEND ".cpp")
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dlap GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE DLAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  dlap_use_cpu_flags(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(program ${DLAP_TEST_PROGRAMS})
  dlap_test_program(${program} ${${program}_FILES})
  dlap_reuse_precompiled(${program} dlap_test_precompiled)
  dlap_unity_build(${program} 5)
endforeach()
# test_image_formats and test_cli_images write their files with the formats' own libraries.
foreach(program test_volumes test_cli)
  if(TARGET ${program})
    target_link_libraries(${program} PRIVATE ${DLAP_IMAGE_LIBRARIES} ZLIB::ZLIB)
    target_include_directories(${program} SYSTEM PRIVATE ${DLAP_IMAGE_INCLUDE_DIRS})
  endif()
endforeach()
if(TARGET dlap_experiments)
  target_link_libraries(test_applications PRIVATE dlap_experiments)
endif()
if(TARGET test_cli)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli PRIVATE DLAP_CLI="$<TARGET_FILE:dlap_cli>"
                                              DLAP_VERSION_STRING="${PROJECT_VERSION}" DLAP_MPIEXEC="${DLAP_MPIEXEC}")
  add_dependencies(test_cli dlap_cli)
endif()

# Writes its files with ITK, whose headers are not precompiled: a program of its own.
if(ITK_FOUND)
  dlap_test_program(test_itk_reader test_itk_reader)
  target_link_libraries(test_itk_reader PRIVATE ${ITK_LIBRARIES})
  target_compile_options(test_itk_reader PRIVATE ${DLAP_ITK_FLAGS})
endif()
