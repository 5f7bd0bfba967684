# Installs the build tree into a fresh prefix, moves it, configures and builds
# examples/consumer (a project of its own) against it with
# find_package(cutfold 0.2 REQUIRED), runs it, and checks what it prints.
#   cmake -DBUILD=... -DSRC=... -DOUT=... -DFLAGS=... -P consumer.cmake
file(REMOVE_RECURSE "${OUT}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${OUT}/prefix")
foreach(f lib/cmake/cutfold/cutfoldConfig.cmake lib/cmake/cutfold/cutfoldConfigVersion.cmake lib/libcutfold.a
          include/cutfold/cutfold.hpp bin/cutfold)
  if(NOT EXISTS "${OUT}/prefix/${f}")
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# Only the public headers are installed: cutfold.hpp's includes, not the
# stages' internal ones.
foreach(f include/cutfold/draw/detail/rest_shapes.hpp include/cutfold/draw/detail/cholesky.hpp
          include/cutfold/exact/dixon.hpp include/cutfold/graph/boost_skeleton.hpp include/cutfold/mesh/generate.hpp
          include/cutfold/core/union_find.hpp)
  if(EXISTS "${OUT}/prefix/${f}")
    message(FATAL_ERROR "the install has the internal header ${f}")
  endif()
endforeach()
file(GLOB_RECURSE installed RELATIVE "${OUT}/prefix/include" "${OUT}/prefix/include/*.hpp")
foreach(h IN LISTS installed)
  file(STRINGS "${OUT}/prefix/include/${h}" includes REGEX "^[ \t]*#[ \t]*include[ \t]+\"cutfold/")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^[^\"]*\"([^\"]+)\".*$" "\\1" included "${line}")
    if(NOT EXISTS "${OUT}/prefix/include/${included}")
      message(FATAL_ERROR "the installed ${h} includes ${included}, which is not installed")
    endif()
  endforeach()
endforeach()
# Relocatable: the package names no path of the machine that built it, and
# a copy of the prefix in another folder (the original gone) still works.
file(GLOB package_files "${OUT}/prefix/lib/cmake/cutfold/*.cmake")
foreach(f IN LISTS package_files)
  file(STRINGS "${f}" absolute REGEX "(\"|;|^)/(usr|home|work|tmp|opt)/")
  if(absolute)
    message(FATAL_ERROR "${f} names an absolute path: ${absolute}")
  endif()
endforeach()
file(COPY "${OUT}/prefix/" DESTINATION "${OUT}/moved")
file(REMOVE_RECURSE "${OUT}/prefix")
run(${CMAKE_COMMAND} -S "${SRC}/examples/consumer" -B "${OUT}/build" "-DCMAKE_PREFIX_PATH=${OUT}/moved"
    "-DCMAKE_CXX_FLAGS=${FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}")
run(${CMAKE_COMMAND} --build "${OUT}/build" -j2)
run("${OUT}/build/consumer")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "cutfold 0\\.2\\.[0-9]+: bijective 1" OR NOT last_output MATCHES "certify: injective 1, flipped: injective 0")
  message(FATAL_ERROR "unexpected output: ${last_output}")
endif()
# A version the package does not satisfy is refused.
file(WRITE "${OUT}/newer/CMakeLists.txt" "cmake_minimum_required(VERSION 3.20)\nproject(p LANGUAGES CXX)\nfind_package(cutfold 0.3 REQUIRED)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${OUT}/newer" -B "${OUT}/newer/build" "-DCMAKE_PREFIX_PATH=${OUT}/moved"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "find_package(cutfold 0.3) accepted version 0.2")
endif()
file(REMOVE_RECURSE "${OUT}")
