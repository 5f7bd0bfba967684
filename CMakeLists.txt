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
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
# SuiteSparse: CHOLMOD (sparse Cholesky) for the optimizer's systems, UMFPACK
# (sparse LU) for the non-symmetric Tutte systems.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

# The CGAL data set (Debian package libcgal-demo) is shipped as a tarball;
# the set-up script unpacks it here.
set(CUTFOLD_DATA_DIR "${CMAKE_BINARY_DIR}/cgal-data/data/meshes" CACHE PATH
    "Folder holding CGAL's meshes (data/meshes of libcgal-demo)")

# The library: every stage in one static library, compiled once and linked
# by the command, the tests and the benchmarks.
add_library(cutfold STATIC
  src/error.cpp
  src/pipeline.cpp
  src/exact/dyadic.cpp
  src/exact/exact_points.cpp
  src/exact/dixon.cpp
  src/exact/rational_points.cpp
  src/core/uv_map.cpp
  src/mesh/soup_readers.cpp
  src/mesh/build_surface.cpp
  src/mesh/generate.cpp
  src/topology/topology.cpp
  src/cut/find_cut.cpp
  src/cut/short_loops_cut.cpp
  src/cut/landmark_cut.cpp
  src/cut/open_along_cut.cpp
  src/cut/disc.cpp
  src/graph/skeleton.cpp
  src/graph/planarity.cpp
  src/graph/embedding.cpp
  src/graph/boost_skeleton.cpp
  src/graph/triconnectivity.cpp
  src/graph/drawing_order.cpp
  src/boundary/split_chords.cpp
  src/boundary/place_boundary.cpp
  src/boundary/corners.cpp
  src/boundary/tree_placement.cpp
  src/boundary/place_disc.cpp
  src/draw/tutte.cpp
  src/draw/optimize.cpp
  src/draw/lattice.cpp
  src/draw/chiba.cpp
  src/draw/btt.cpp
  src/draw/draw_disc.cpp
  src/draw/float32.cpp
  src/draw/rest_shapes.cpp
  src/draw/cholesky.cpp
  src/draw/untangle.cpp
  src/augment/augment_cut.cpp
  src/locate/locate.cpp
  src/overlay/overlay.cpp
  src/overlay/estimate.cpp
  src/patch/patch.cpp
  src/morph/morph.cpp
  src/morph/landmarks.cpp
  src/morph/consistent_cuts.cpp
  src/morph/composed_map.cpp
  src/morph/frame_intersections.cpp
  src/morph/correspondence.cpp
  src/quality/quality.cpp
  src/quality/uv_map_quality.cpp
  src/certify/certify.cpp
  src/certify/straight_line.cpp
  src/certify/uv_map.cpp
  src/render/image.cpp
  src/render/render.cpp
  src/io/write_texture.cpp
  src/io/output_set.cpp
  src/io/write_cut.cpp
  src/io/write_gltf.cpp
  src/io/read_uv_map.cpp
  src/texture/texture.cpp
  src/api/arrays.cpp
)
# Boost's chrobak_payne_drawing.hpp trips GCC 12's -Wmaybe-uninitialized.
set_source_files_properties(src/draw/lattice.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# Position independent, so that the Python module (a shared object) links it.
set_target_properties(cutfold PROPERTIES POSITION_INDEPENDENT_CODE ON)
set_source_files_properties(src/api/arrays.cpp PROPERTIES COMPILE_DEFINITIONS CUTFOLD_VERSION="${PROJECT_VERSION}")
target_include_directories(cutfold PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(cutfold PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cutfold
  PUBLIC CGAL::CGAL
  PRIVATE Eigen3::Eigen PNG::PNG nlohmann_json::nlohmann_json Threads::Threads
          ${MPFR_LIBRARY} ${GMPXX_LIBRARY} ${GMP_LIBRARY} ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY})

# CGAL's exact overlay, the peer the tests and benchmarks check and measure
# overlay_drawings against (not part of the library).
add_library(cutfold_peer_overlay STATIC benchmarks/peer_overlay.cpp)
target_include_directories(cutfold_peer_overlay PUBLIC ${CMAKE_SOURCE_DIR}/benchmarks)
target_link_libraries(cutfold_peer_overlay PUBLIC cutfold)
# CGAL 5.5's Arrangement_2 iterators static_cast a base face record to the
# derived face type, which UBSan's vptr check reports; the peer is CGAL's
# code, not ours, so that one check is off for it in sanitizer builds.
if(CMAKE_CXX_FLAGS MATCHES "fsanitize=[^ ]*undefined")
  set_source_files_properties(benchmarks/peer_overlay.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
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
endif()

# The installed package: headers, the library, the command, and
# cutfoldConfig.cmake with its version file, so that another project writes
# find_package(cutfold 0.2 REQUIRED) and links cutfold::cutfold.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS cutfold EXPORT cutfoldTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS cutfold_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/cutfold DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cutfoldTargets NAMESPACE cutfold:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cutfold)
configure_package_config_file(cmake/cutfoldConfig.cmake.in ${CMAKE_BINARY_DIR}/cutfoldConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cutfold)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cutfoldConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cutfoldConfig.cmake ${CMAKE_BINARY_DIR}/cutfoldConfigVersion.cmake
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
