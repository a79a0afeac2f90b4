# The Python module `dlap` (pybind11): python/dlap/ is the package, _dlap its compiled part.
# The build tree holds an importable package in ${CMAKE_CURRENT_BINARY_DIR} (PYTHONPATH=that
# folder); `cmake --install` puts it into DLAP_PYTHON_INSTALL_DIR under the prefix.
file(GLOB DLAP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (a long serial link on small machines, for nothing measurable).
pybind11_add_module(_dlap MODULE NO_EXTRAS ${DLAP_PYTHON_SOURCES})
set_target_properties(_dlap PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(_dlap PRIVATE dlap)
target_compile_options(_dlap PRIVATE -Wall -Wextra)
target_compile_definitions(_dlap PRIVATE DLAP_VERSION_STRING="${PROJECT_VERSION}")
dlap_use_cpu_flags(_dlap)
dlap_precompile(_dlap)
dlap_unity_build(_dlap 8)
set(DLAP_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/dlap)
set_target_properties(_dlap PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DLAP_PYTHON_PACKAGE_DIR})

# The pure-Python part, copied next to _dlap at build time (edits are picked up by a rebuild).
file(GLOB DLAP_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dlap/*.py)
set(DLAP_PYTHON_COPIES)
foreach(file ${DLAP_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${DLAP_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${DLAP_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${file} VERBATIM)
  list(APPEND DLAP_PYTHON_COPIES ${DLAP_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(dlap_python_files ALL DEPENDS ${DLAP_PYTHON_COPIES})
add_dependencies(_dlap dlap_python_files)

# Where `cmake --install` puts the package, relative to the prefix: lib/python3.X/dist-packages
# for an interpreter that searches dist-packages (Debian's: /usr/local/lib/python3.X/dist-packages
# is on its path), else lib/python3.X/site-packages.
if(NOT DEFINED DLAP_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sys; d = 'dist' if any(p.endswith('dist-packages') for p in sys.path) else 'site'; print('lib/python%d.%d/%s-packages' % (sys.version_info[0], sys.version_info[1], d))"
    OUTPUT_VARIABLE DLAP_PYTHON_RELATIVE OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(DLAP_PYTHON_INSTALL_DIR ${DLAP_PYTHON_RELATIVE} CACHE STRING
      "Where cmake --install puts the Python package dlap, relative to the prefix")
endif()
install(TARGETS _dlap LIBRARY DESTINATION ${DLAP_PYTHON_INSTALL_DIR}/dlap)
install(FILES ${DLAP_PYTHON_FILES} DESTINATION ${DLAP_PYTHON_INSTALL_DIR}/dlap)

if(DLAP_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, scipy" RESULT_VARIABLE DLAP_PYTEST_MISSING
                  OUTPUT_QUIET ERROR_QUIET)
  if(DLAP_PYTEST_MISSING)
    message(WARNING "dlap: the Python tests need pytest and scipy for ${Python3_EXECUTABLE} "
                    "(python3-pytest python3-scipy; scripts/install-deps.sh): test python.pytest fails until then")
  endif()
  # pytest through the interpreter the module was built for, on the build tree's package.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
                   ${PROJECT_SOURCE_DIR}/examples/python)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};DLAP_CLI=$<$<TARGET_EXISTS:dlap_cli>:$<TARGET_FILE:dlap_cli>>;DLAP_DATA=${PROJECT_SOURCE_DIR}/data;MPLBACKEND=Agg"
    TIMEOUT 900)
  if(DLAP_SANITIZE)
    # The interpreter is not instrumented: the sanitizer runtimes must be loaded first, and
    # CPython's own allocations at exit are not leaks of ours.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE DLAP_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE DLAP_LIBUBSAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    set_property(TEST python.pytest APPEND PROPERTY ENVIRONMENT
                 "LD_PRELOAD=${DLAP_LIBASAN}:${DLAP_LIBUBSAN}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
