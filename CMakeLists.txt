cmake_minimum_required(VERSION 3.20)
project(cutfold VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CUTFOLD_WERROR "Treat warnings as errors" OFF)
option(CUTFOLD_BUILD_TESTS "Build the test suite" ON)
option(CUTFOLD_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CUTFOLD_BUILD_PYTHON "Build the Python module (pybind11)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict inside libstdc++ string concatenation (GCC bug
# 105329, a false positive); it would break -Werror builds.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(CUTFOLD_WERROR)
  add_compile_options(-Werror)
endif()

find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)  # morph draws its two maps at once
# GMP, MPFR and SuiteSparse (CHOLMOD, sparse Cholesky, for the optimizer's
# systems; UMFPACK, sparse LU, for the non-symmetric Tutte systems) as
# imported targets cutfold::gmp ... (the installed package finds them the
# same way).
include(cmake/cutfoldDependencies.cmake)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

# The CGAL data set (Debian package libcgal-demo) is shipped as a tarball;
# the set-up script unpacks it here.
set(CUTFOLD_DATA_DIR "${CMAKE_BINARY_DIR}/cgal-data/data/meshes" CACHE PATH
    "Folder holding CGAL's meshes (data/meshes of libcgal-demo)")

# The library: one object library per stage (cmake/layers.txt names the
# stages and what each may use), compiled once; `cutfold`, the static
# library the command, the tests, the benchmarks and the installed package
# link, is all of them. cmake/layers.cmake also links a probe per stage
# against only the stages it may use, so that a call pointing up the
# pipeline fails the build.
# Boost's chrobak_payne_drawing.hpp trips GCC 12's -Wmaybe-uninitialized.
set_source_files_properties(src/draw/lattice.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
set_source_files_properties(src/api/arrays.cpp PROPERTIES COMPILE_DEFINITIONS CUTFOLD_VERSION="${PROJECT_VERSION}")
# The viewer pages (docs/viewer.md): the page's own script, src/io/viewer.js,
# compiled in as a string; three.js (Debian's libjs-three) read from
# CUTFOLD_THREE_DIR when a page is written.
set(CUTFOLD_THREE_DIR "/usr/share/javascript/three" CACHE PATH "three.js (build/three.min.js, examples/js/controls/OrbitControls.js)")
file(READ ${CMAKE_SOURCE_DIR}/src/io/viewer.js _viewer_js)
string(FIND "${_viewer_js}" ")cfviewer\"" _viewer_delim)
if(NOT _viewer_delim EQUAL -1)
  message(FATAL_ERROR "src/io/viewer.js holds the raw string's delimiter")
endif()
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/viewer_js.inc
     CONTENT "R\"cfviewer(@_viewer_js@)cfviewer\"" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/io/viewer.js)
set_source_files_properties(src/io/viewer.cpp PROPERTIES
  COMPILE_DEFINITIONS CUTFOLD_THREE_DIR="${CUTFOLD_THREE_DIR}"
  INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated)
set(CUTFOLD_THIRD_PARTY
    CGAL::CGAL Eigen3::Eigen PNG::PNG nlohmann_json::nlohmann_json Threads::Threads
    cutfold::mpfr cutfold::gmpxx cutfold::gmp cutfold::cholmod cutfold::umfpack)
include(cmake/layers.cmake)
add_library(cutfold STATIC ${CUTFOLD_LAYER_OBJECTS})
# Position independent, so that the Python module (a shared object) links it.
set_target_properties(cutfold PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(cutfold PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(cutfold PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cutfold
  PUBLIC CGAL::CGAL
  PRIVATE Eigen3::Eigen PNG::PNG nlohmann_json::nlohmann_json Threads::Threads
          cutfold::mpfr cutfold::gmpxx cutfold::gmp cutfold::cholmod cutfold::umfpack)

# CGAL's exact overlay, the peer the tests check and the benchmarks measure
# overlay_drawings against (peers/: neither the library, nor the tests, nor
# the benchmarks, but used by both of the last two).
add_library(cutfold_peer_overlay STATIC peers/peer_overlay.cpp)
target_include_directories(cutfold_peer_overlay PUBLIC ${CMAKE_SOURCE_DIR}/peers)
target_link_libraries(cutfold_peer_overlay PUBLIC cutfold)
# CGAL 5.5's Arrangement_2 iterators static_cast a base face record to the
# derived face type, which UBSan's vptr check reports; the peer is CGAL's
# code, not ours, so that one check is off for it in sanitizer builds.
if(CMAKE_CXX_FLAGS MATCHES "fsanitize=[^ ]*undefined")
  set_source_files_properties(peers/peer_overlay.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

add_executable(cutfold_cli src/cli/main.cpp src/cli/batch.cpp)
set_target_properties(cutfold_cli PROPERTIES OUTPUT_NAME cutfold)
target_link_libraries(cutfold_cli PRIVATE cutfold CLI11::CLI11 nlohmann_json::nlohmann_json)

# The Python module `cutfold`, for Debian's python3 (the interpreter with
# python3-numpy and python3-pybind11): build/python/cutfold*.so.
if(CUTFOLD_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(cutfold_python NO_EXTRAS src/python/module.cpp)  # no LTO: the library is not built with it
  set_target_properties(cutfold_python PROPERTIES OUTPUT_NAME cutfold LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(cutfold_python PRIVATE cutfold)
  # Its type stubs beside it (python/cutfold.pyi; a test holds them to the module).
  configure_file(${CMAKE_SOURCE_DIR}/python/cutfold.pyi ${CMAKE_BINARY_DIR}/python/cutfold.pyi COPYONLY)
  # `cmake --install` puts the module and its stubs (component `python`)
  # where the interpreter imports from: its platlib, taken relative to the
  # install prefix when it lies under it (Debian's python3 and the prefix
  # /usr/local: lib/python3.11/dist-packages), else the prefix's
  # lib/pythonX.Y/site-packages.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${_platlib}" NORMALIZE _platlib_under_prefix)
  if(_platlib_under_prefix)
    cmake_path(RELATIVE_PATH _platlib BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX} OUTPUT_VARIABLE _python_dir)
  else()
    set(_python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
  set(CUTFOLD_PYTHON_INSTALL_DIR "${_python_dir}" CACHE PATH
      "Where cmake --install puts the Python module (relative: under the install prefix)")
  install(TARGETS cutfold_python LIBRARY DESTINATION ${CUTFOLD_PYTHON_INSTALL_DIR} COMPONENT python)
  install(FILES ${CMAKE_SOURCE_DIR}/python/cutfold.pyi DESTINATION ${CUTFOLD_PYTHON_INSTALL_DIR} COMPONENT python)
endif()

# The installed package: headers, the library, the command, and
# cutfoldConfig.cmake with its version file, so that another project writes
# find_package(cutfold 0.2 REQUIRED) and links cutfold::cutfold.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS cutfold EXPORT cutfoldTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS cutfold_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Only the public headers: cutfold/cutfold.hpp (arrays, no CGAL),
# cutfold/stages.hpp (the stage-level API) and what they include,
# followed include by include (detail/ headers and the stages' internal
# ones, which no public header includes, stay in the source tree).
set(_public_headers "")
set(_to_visit cutfold/cutfold.hpp cutfold/stages.hpp)
while(_to_visit)
  list(POP_FRONT _to_visit _header)
  if(_header IN_LIST _public_headers)
    continue()
  endif()
  list(APPEND _public_headers ${_header})
  file(STRINGS ${CMAKE_SOURCE_DIR}/include/${_header} _includes REGEX "^[ \t]*#[ \t]*include[ \t]+\"cutfold/")
  foreach(_line IN LISTS _includes)
    string(REGEX REPLACE "^[^\"]*\"([^\"]+)\".*$" "\\1" _included "${_line}")
    list(APPEND _to_visit ${_included})
  endforeach()
endwhile()
list(SORT _public_headers)
foreach(_header IN LISTS _public_headers)
  get_filename_component(_dir ${_header} DIRECTORY)
  install(FILES include/${_header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${_dir})
endforeach()
install(EXPORT cutfoldTargets NAMESPACE cutfold:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cutfold)
configure_package_config_file(cmake/cutfoldConfig.cmake.in ${CMAKE_BINARY_DIR}/cutfoldConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cutfold)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cutfoldConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cutfoldConfig.cmake ${CMAKE_BINARY_DIR}/cutfoldConfigVersion.cmake
              cmake/cutfoldDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cutfold)

if(CUTFOLD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CUTFOLD_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# Boost 1.74's Boyer-Myrvold implementation trips GCC 12's
# -Wmaybe-uninitialized inside its own headers (false positives in
# boyer_myrvold_impl.hpp); silence it for the one file that instantiates it.
set_source_files_properties(src/graph/planarity.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
