cmake_minimum_required(VERSION 3.25)
project(dlap VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Laplace-Beltrami operator and differential geometry on digital surfaces, built on CGAL")

# A parent project chooses its own build type.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# CGAL warns when the build type is not set the way it likes; we set ours above.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

# The programs and the documentation default to on when dlap is the top-level project and to
# off when it is a subproject (add_subdirectory, FetchContent): a parent gets the library only.
option(DLAP_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(DLAP_BUILD_APPS "Build the dlap command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(DLAP_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(DLAP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(DLAP_BUILD_DOCS "Add the Doxygen API reference target doc (and the test doc.doxygen)" ${PROJECT_IS_TOP_LEVEL})
option(DLAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DLAP_BUILD_FUZZERS "Build the libFuzzer programs of fuzz/ (needs clang; see scripts/fuzz.sh)" OFF)
# DLAP_USE_AVX2 (OFF) and dlap_use_cpu_flags(): see the file.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/dlap_cpu_flags.cmake)
# DLAP_PRECOMPILED_HEADERS (ON), dlap_precompile() and dlap_reuse_precompiled(): see the file.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/dlap_precompiled_headers.cmake)
# DLAP_UNITY_BUILD (ON) and dlap_unity_build(): see the file.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/dlap_unity_build.cmake)

if(DLAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12's flow analysis through the sanitizers' checks reports copies of std::optional and
  # boost::optional (dlap's named parameters, CGAL's ray casting) as maybe uninitialised; the
  # Release build, which has none of those checks, is warning-free.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CGAL 5.5 REQUIRED COMPONENTS ImageIO)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# oneTBB is optional (DLAP_WITH_TBB): without it every loop runs serially (support/parallel.h).
option(DLAP_WITH_TBB "Run dlap's loops in parallel on oneTBB when it is found" ON)
set(DLAP_TBB_TARGET "")
if(DLAP_WITH_TBB)
  find_package(TBB QUIET)
  if(TBB_FOUND)
    set(DLAP_TBB_TARGET TBB::tbb)
  endif()
endif()
if(NOT DLAP_TBB_TARGET)
  message(STATUS "dlap: oneTBB off or not found: the library runs serially")
endif()
find_package(ZLIB REQUIRED)
find_package(muparser REQUIRED)
# Image readers (src/io): libtiff, libhdf5, teem (NRRD) and libnifti2. NIfTI's CMake package
# names executables Debian does not install, so its two libraries are found directly.
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DLAP_HDF5 REQUIRED hdf5)  # FindHDF5 would need the C language enabled
find_path(DLAP_NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(DLAP_NIFTI2_LIBRARY nifti2)
find_library(DLAP_ZNZ_LIBRARY znz)
find_path(DLAP_TEEM_INCLUDE_DIR teem/nrrd.h)
find_library(DLAP_TEEM_LIBRARY teem)
foreach(required DLAP_NIFTI_INCLUDE_DIR DLAP_NIFTI2_LIBRARY DLAP_ZNZ_LIBRARY DLAP_TEEM_INCLUDE_DIR DLAP_TEEM_LIBRARY)
  if(NOT ${required})
    message(FATAL_ERROR "dlap: ${required} not found: install libnifti2-dev and libteem-dev (scripts/install-deps.sh)")
  endif()
endforeach()
set(DLAP_IMAGE_LIBRARIES ${TIFF_LIBRARIES} ${DLAP_HDF5_LINK_LIBRARIES} ${DLAP_NIFTI2_LIBRARY} ${DLAP_ZNZ_LIBRARY}
                         ${DLAP_TEEM_LIBRARY})
set(DLAP_IMAGE_INCLUDE_DIRS ${TIFF_INCLUDE_DIRS} ${DLAP_HDF5_INCLUDE_DIRS} ${DLAP_NIFTI_INCLUDE_DIR} ${DLAP_TEEM_INCLUDE_DIR})

# The optional ITK backend: DICOM series and a few more formats (src/io/itk_reader.cpp). Only
# the modules it registers are linked: ITK's NIfTI module would put a second NIfTI library
# (same symbol names as libnifti2) into the program.
option(DLAP_WITH_ITK "Read DICOM series (and .vtk, .gipl, .mrc) through ITK when it is found" ON)
set(DLAP_ITK_MODULES ITKCommon ITKIOImageBase ITKGDCM ITKIOGDCM ITKIOVTK ITKIOGIPL ITKIOMRC)
if(DLAP_WITH_ITK)
  enable_language(C)  # ITK's config runs FindHDF5, which compiles a C test
  find_package(ITK 5 QUIET COMPONENTS ${DLAP_ITK_MODULES})
endif()
if(ITK_FOUND)
  message(STATUS "dlap: ITK ${ITK_VERSION}: DICOM series, .vtk, .gipl, .mrc")
else()
  message(STATUS "dlap: ITK off or not found: no DICOM (libinsighttoolkit5-dev brings it)")
endif()

# ---------------------------------------------------------------- the library
# Templates live in include/dlap; what needs no template (IO, formulas) is compiled here.
file(GLOB_RECURSE DLAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER DLAP_SOURCES EXCLUDE REGEX "/src/io/itk_(reader|absent)\\.cpp$")
if(ITK_FOUND)
  list(APPEND DLAP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/io/itk_reader.cpp)
else()
  list(APPEND DLAP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/io/itk_absent.cpp)
endif()
add_library(dlap ${DLAP_SOURCES})
add_library(dlap::dlap ALIAS dlap)
target_include_directories(dlap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(dlap PUBLIC cxx_std_17)
target_link_libraries(dlap PUBLIC CGAL::CGAL CGAL::CGAL_ImageIO Eigen3::Eigen ${DLAP_TBB_TARGET}
                           PRIVATE ZLIB::ZLIB muparser::muparser ${DLAP_IMAGE_LIBRARIES})
target_include_directories(dlap SYSTEM PRIVATE ${DLAP_IMAGE_INCLUDE_DIRS})
# L_h's banded kernel is compiled for SSE2, AVX2 and AVX-512 and picks one at run time; its sums
# use fused multiply-adds where the instruction set has them (-std=c++17 turns contraction off).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/operators/banded_rows.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/operators/gaussian_sums.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
if(ITK_FOUND)
  target_link_libraries(dlap PRIVATE ${ITK_LIBRARIES})
  # ITK's include directories for its one file only: the rest builds the same with or without it.
  set(DLAP_ITK_FLAGS)
  foreach(dir ${ITK_INCLUDE_DIRS})
    if(NOT dir STREQUAL "/usr/include")  # a system directory already; -isystem would reorder it
      list(APPEND DLAP_ITK_FLAGS "-isystem${dir}")
    endif()
  endforeach()
  set_source_files_properties(src/io/itk_reader.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON COMPILE_OPTIONS "${DLAP_ITK_FLAGS}")
endif()
target_compile_options(dlap PRIVATE -Wall -Wextra)
if(DLAP_TBB_TARGET)
  target_compile_definitions(dlap PUBLIC DLAP_HAS_TBB=1)
endif()
dlap_use_cpu_flags(dlap)
dlap_precompile(dlap)
dlap_unity_build(dlap 8)
if(DLAP_USE_AVX2)
  # Part of dlap's usage requirements: every user of the headers must agree with the
  # library on Eigen's alignment (see cmake/dlap_cpu_flags.cmake).
  target_compile_definitions(dlap PUBLIC EIGEN_MAX_ALIGN_BYTES=32)
endif()
if(DLAP_SANITIZE)
  # CGAL 5.5's Eigen_sparse_matrix leaves its bool m_is_symmetric uninitialised and
  # Heat_method_3::build() swaps it: UBSan's bool check aborts there (a CGAL bug, not ours).
  set_source_files_properties(src/applications/geodesics.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
endif()
set_target_properties(dlap PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---------------------------------------------------------------- install and export
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dlap EXPORT dlapTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dlap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dlapTargets NAMESPACE dlap:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dlap)
if(DLAP_TBB_TARGET)
  set(DLAP_HAS_TBB_CONFIG TRUE)
else()
  set(DLAP_HAS_TBB_CONFIG FALSE)
endif()
if(ITK_FOUND)
  set(DLAP_HAS_ITK_CONFIG TRUE)
else()
  set(DLAP_HAS_ITK_CONFIG FALSE)
endif()
configure_package_config_file(cmake/dlapConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dlapConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dlap)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dlapConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dlapConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/dlapConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dlap)

# ---------------------------------------------------------------- programs
if(DLAP_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  # The experiments E1-E4 of METHOD §8 (not installed): `dlap study` runs them, the tests
  # check their claims in-process.
  file(GLOB DLAP_EXPERIMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/experiments/*.cpp)
  add_library(dlap_experiments STATIC ${DLAP_EXPERIMENT_SOURCES})
  target_include_directories(dlap_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dlap_experiments PUBLIC dlap PRIVATE nlohmann_json::nlohmann_json)
  target_compile_options(dlap_experiments PRIVATE -Wall -Wextra)
  dlap_use_cpu_flags(dlap_experiments)
  dlap_precompile(dlap_experiments)
  dlap_unity_build(dlap_experiments 8)

  file(GLOB DLAP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
  add_executable(dlap_cli ${DLAP_APP_SOURCES})
  set_target_properties(dlap_cli PROPERTIES OUTPUT_NAME dlap)
  target_link_libraries(dlap_cli PRIVATE dlap dlap_experiments CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(dlap_cli PRIVATE -Wall -Wextra)
  # The version of `dlap --version`, from project() above: the one place it is written.
  target_compile_definitions(dlap_cli PRIVATE DLAP_VERSION_STRING="${PROJECT_VERSION}")
  dlap_use_cpu_flags(dlap_cli)
  dlap_reuse_precompiled(dlap_cli dlap_experiments)
  dlap_unity_build(dlap_cli 8)
  # MPI (issue #20): `mpirun -np P dlap curvature` shares slabs among the ranks; only
  # apps/processes.cpp sees MPI, the rest of the tool and the library never do.
  option(DLAP_WITH_MPI "Share dlap curvature's slabs among MPI ranks when MPI is found" ON)
  if(DLAP_WITH_MPI)
    find_package(MPI COMPONENTS CXX QUIET)
  endif()
  if(DLAP_WITH_MPI AND MPI_CXX_FOUND)
    message(STATUS "dlap: MPI ${MPI_CXX_VERSION}: mpirun -np P dlap curvature shares slabs (${MPIEXEC_EXECUTABLE})")
    target_link_libraries(dlap_cli PRIVATE MPI::MPI_CXX)
    set_source_files_properties(apps/processes.cpp PROPERTIES COMPILE_DEFINITIONS DLAP_WITH_MPI SKIP_UNITY_BUILD_INCLUSION ON
                                SKIP_PRECOMPILE_HEADERS ON)
    set(DLAP_MPIEXEC "${MPIEXEC_EXECUTABLE}")
  else()
    message(STATUS "dlap: MPI off or not found: dlap runs as one process (libopenmpi-dev brings MPI)")
    set(DLAP_MPIEXEC "")
  endif()
  install(TARGETS dlap_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(DLAP_BUILD_TESTS)
  enable_testing()  # before examples/, which registers its programs as tests
endif()

# API reference (Doxygen, target `doc`; test doc.doxygen when tests are on). See doc/CMakeLists.txt.
if(DLAP_BUILD_DOCS)
  add_subdirectory(doc)
endif()

if(DLAP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(DLAP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

if(DLAP_BUILD_TESTS)
  add_subdirectory(test)
endif()

# The Python module (python/): on when pybind11 and numpy are found for the interpreter
# (Python3_EXECUTABLE, by default Debian's /usr/bin/python3 when it exists: the python3 first on
# PATH may be another interpreter without numpy).
option(DLAP_BUILD_PYTHON "Build the Python module dlap when pybind11 and numpy are found" ${PROJECT_IS_TOP_LEVEL})
if(DLAP_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "dlap: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, numpy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
    add_subdirectory(python)
  else()
    message(STATUS "dlap: no Python module (needs pybind11-dev and python3-numpy for ${Python3_EXECUTABLE})")
  endif()
endif()

if(DLAP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
