# The API reference: Doxygen on the headers of include/dlap (doc/Doxyfile.in, main page
# doc/api_mainpage.md). Target `doc` (not part of ALL) writes <build>/doc/html/index.html;
# the test `doc.doxygen` builds it and fails on any Doxygen warning (WARN_AS_ERROR =
# FAIL_ON_WARNINGS: doxygen exits non-zero when it printed a warning).
# The manual quotes the examples: doc.manual_snippets fails when a quotation in doc/manual.md
# differs from the code between its //! [label] markers in examples/ (scripts/manual_snippets.py).
if(DLAP_BUILD_TESTS)
  find_program(DLAP_PYTHON3 python3)
  if(DLAP_PYTHON3)
    add_test(NAME doc.manual_snippets
             COMMAND ${DLAP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/manual_snippets.py --check
                     ${PROJECT_SOURCE_DIR}/doc/manual.md)
    # Every relative link and picture of the README and of the pages of doc/ exists.
    file(GLOB DLAP_DOC_PAGES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/doc/*.md)
    add_test(NAME doc.links
             COMMAND ${DLAP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_links.py
                     ${PROJECT_SOURCE_DIR}/README.md ${DLAP_DOC_PAGES})
  endif()
endif()

find_package(Doxygen 1.9.4 QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "dlap: doxygen >= 1.9.4 not found: no target doc, no test doc.doxygen")
  return()
endif()

set(DLAP_DOC_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)

# Always rerun (under a second): Doxygen's inputs are the headers, the main page and examples/.
add_custom_target(doc
  COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Doxygen: API reference in ${CMAKE_CURRENT_BINARY_DIR}/html/index.html"
  VERBATIM)

if(DLAP_BUILD_TESTS)
  add_test(NAME doc.doxygen COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The exit status fails the test on a warning; the regex as well, should it ever not.
  set_tests_properties(doc.doxygen PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "warning:;error:")
endif()
