find_package(GTest REQUIRED)
include(GoogleTest)

# Every test/test_*.cpp is one GoogleTest program, mirroring one header of include/dlap.
file(GLOB DLAP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${DLAP_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dlap GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE DLAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             DLAP_CLI="$<$<TARGET_EXISTS:dlap_cli>:$<TARGET_FILE:dlap_cli>>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
