find_package(GTest REQUIRED)
include(GoogleTest)

# Every test/test_*.cpp is one GoogleTest program, mirroring one header of include/dlap
# (test_cli*.cpp run the dlap tool itself; test_experiments.cpp checks experiments/).
# One precompiled header for every test program (cmake/precompiled.h and GoogleTest), on an
# empty anchor target with the tests' flags.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/precompiled_anchor.cpp "")
add_library(dlap_test_precompiled OBJECT ${CMAKE_CURRENT_BINARY_DIR}/precompiled_anchor.cpp)
target_link_libraries(dlap_test_precompiled PRIVATE dlap GTest::gtest)
target_compile_options(dlap_test_precompiled PRIVATE -Wall -Wextra)
dlap_use_cpu_flags(dlap_test_precompiled)
dlap_precompile(dlap_test_precompiled <gtest/gtest.h>)

file(GLOB DLAP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${DLAP_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^test_cli" is_cli_test ${name})
  if((is_cli_test AND NOT TARGET dlap_cli) OR (name STREQUAL "test_experiments" AND NOT TARGET dlap_experiments)
     OR (name STREQUAL "test_itk_reader" AND NOT ITK_FOUND))
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dlap GTest::gtest GTest::gtest_main)
  if(name STREQUAL "test_experiments")
    target_link_libraries(${name} PRIVATE dlap_experiments)
  endif()
  if(name STREQUAL "test_image_formats")  # writes its files with the formats' own libraries
    target_link_libraries(${name} PRIVATE ${DLAP_IMAGE_LIBRARIES} ZLIB::ZLIB)
    target_include_directories(${name} SYSTEM PRIVATE ${DLAP_IMAGE_INCLUDE_DIRS})
  endif()
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  dlap_use_cpu_flags(${name})
  if(name STREQUAL "test_itk_reader")  # writes its files with ITK; ITK's headers are not precompiled
    target_link_libraries(${name} PRIVATE ${ITK_LIBRARIES})
    target_compile_options(${name} PRIVATE ${DLAP_ITK_FLAGS})
  else()
    dlap_reuse_precompiled(${name} dlap_test_precompiled)
  endif()
  target_compile_definitions(${name} PRIVATE DLAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  if(is_cli_test)
    find_package(nlohmann_json 3 REQUIRED)
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE DLAP_CLI="$<TARGET_FILE:dlap_cli>"
                                               DLAP_VERSION_STRING="${PROJECT_VERSION}")
    add_dependencies(${name} dlap_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
