find_package(GTest REQUIRED)
include(GoogleTest)

add_library(cutfold_checker STATIC support/independent_checker.cpp support/overlap_checker.cpp)
target_include_directories(cutfold_checker PUBLIC support)
target_link_libraries(cutfold_checker PUBLIC cutfold::gmpxx cutfold::gmp)

function(cutfold_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cutfold cutfold_checker GTest::gtest GTest::gtest_main
                        cutfold::mpfr cutfold::gmpxx cutfold::gmp)
  target_compile_definitions(${name} PRIVATE
    CUTFOLD_DATA_DIR="${CUTFOLD_DATA_DIR}"
    CUTFOLD_MANIFEST="${CMAKE_CURRENT_SOURCE_DIR}/data/cgal_meshes.txt"
    CUTFOLD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CUTFOLD_CLI="$<TARGET_FILE:cutfold_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

cutfold_test(test_mesh mesh/test_readers.cpp mesh/test_build_surface.cpp topology/test_topology.cpp)
cutfold_test(test_pipeline cut/test_cut.cpp boundary/test_boundary.cpp boundary/test_ear_repair.cpp certify/test_certify.cpp
             texture/test_chain.cpp)
cutfold_test(test_graph graph/test_graph.cpp)
cutfold_test(test_api api/test_arrays.cpp api/test_errors.cpp)
target_compile_definitions(test_api PRIVATE CUTFOLD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cutfold_test(test_uv_map certify/test_uv_map.cpp certify/test_gutter.cpp io/test_output_set.cpp texture/test_projection.cpp)
target_compile_options(test_graph PRIVATE -Wno-maybe-uninitialized)
cutfold_test(test_dataset texture/test_dataset.cpp)
cutfold_test(test_atlas texture/test_atlas.cpp)
add_dependencies(test_atlas cutfold_cli)
target_include_directories(test_atlas PRIVATE ${CMAKE_SOURCE_DIR}/src/atlas)  # chart_disc.hpp
target_compile_definitions(test_atlas PRIVATE CUTFOLD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           CUTFOLD_NODE_MODULES="${CMAKE_BINARY_DIR}/node/node_modules")
cutfold_test(test_cli texture/test_cli.cpp io/test_foreign_readers.cpp)
add_dependencies(test_cli cutfold_cli)
# A reader that is not cutfold's, for what cutfold writes (scripts/setup.sh installs it).
find_package(tinyobjloader REQUIRED)
target_link_libraries(test_cli PRIVATE tinyobjloader::tinyobjloader_double)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE CUTFOLD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           CUTFOLD_NODE_MODULES="${CMAKE_BINARY_DIR}/node/node_modules")
cutfold_test(test_hard_inputs draw/test_hard_inputs.cpp ${CMAKE_SOURCE_DIR}/benchmarks/hard/hard_inputs.cpp)
target_include_directories(test_hard_inputs PRIVATE ${CMAKE_SOURCE_DIR}/benchmarks/hard)
cutfold_test(test_usable_maps draw/test_optimize.cpp draw/test_cholesky.cpp draw/test_untangle.cpp quality/test_quality.cpp draw/test_lattice.cpp draw/test_relax.cpp draw/test_chiba.cpp draw/test_btt.cpp
             draw/test_conformance.cpp draw/test_tutte.cpp draw/test_multilevel.cpp)
# test_tutte.cpp checks the optimizer's private face pattern (src/draw/rest_shapes.hpp).
target_include_directories(test_usable_maps PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(test_usable_maps PRIVATE Eigen3::Eigen)  # the face energy's test-side eigensolver

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Layers.IncludesPointDownThePipeline
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py ${CMAKE_SOURCE_DIR})

add_library(cutfold_fuzz_one STATIC fuzz/fuzz_one.cpp ${CMAKE_SOURCE_DIR}/src/cli/batch.cpp)
target_include_directories(cutfold_fuzz_one PRIVATE ${CMAKE_SOURCE_DIR}/src/cli)
target_link_libraries(cutfold_fuzz_one PUBLIC cutfold nlohmann_json::nlohmann_json)
cutfold_test(test_fuzz fuzz/test_fuzz.cpp)
target_link_libraries(test_fuzz PRIVATE cutfold_fuzz_one)
target_compile_definitions(test_fuzz PRIVATE CUTFOLD_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")

# libFuzzer targets: cmake -DCUTFOLD_FUZZ=ON with clang (scripts/sanitize.sh).
option(CUTFOLD_FUZZ "build libFuzzer targets (clang)" OFF)
if(CUTFOLD_FUZZ)
  set(kinds off obj ply stl uv side corr landmarks list results)
  set(index 0)
  foreach(kind IN LISTS kinds)
    add_executable(fuzz_${kind} fuzz/fuzz_target.cpp)
    target_compile_definitions(fuzz_${kind} PRIVATE CUTFOLD_FUZZ_KIND=${index})
    target_compile_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${kind} PRIVATE cutfold_fuzz_one cutfold::mpfr cutfold::gmpxx cutfold::gmp)
    math(EXPR index "${index} + 1")
  endforeach()
endif()

cutfold_test(test_patch patch/test_patch.cpp)
target_link_libraries(test_patch PRIVATE nlohmann_json::nlohmann_json)
cutfold_test(test_overlay overlay/test_overlay.cpp exact/test_rational_points.cpp)
target_link_libraries(test_overlay PRIVATE cutfold_peer_overlay)
cutfold_test(test_correspondence morph/test_correspondence.cpp morph/test_seamless.cpp morph/test_composed_map.cpp morph/test_morph_bounds.cpp)
target_compile_definitions(test_correspondence PRIVATE CUTFOLD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           CUTFOLD_NODE_MODULES="${CMAKE_BINARY_DIR}/node/node_modules")
target_link_libraries(test_correspondence PRIVATE nlohmann_json::nlohmann_json)

# The installed package, used by a project of its own (examples/consumer).
add_test(NAME Install.ConsumerProjectFindsLinksAndRuns
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_SOURCE_DIR}
                 -DOUT=${CMAKE_BINARY_DIR}/consumer-test "-DFLAGS=${CMAKE_CXX_FLAGS}"
                 -DCXX=${CMAKE_CXX_COMPILER} -DDATA=${CUTFOLD_DATA_DIR}
                 -P ${CMAKE_SOURCE_DIR}/tests/install/consumer.cmake)
set_tests_properties(Install.ConsumerProjectFindsLinksAndRuns PROPERTIES RESOURCE_LOCK cutfold_build_tree)

# The Python module installed by pip into a fresh venv and by cmake --install,
# each imported from a folder of its own.
if(CUTFOLD_BUILD_PYTHON)
  foreach(_how pip cmake)
    add_test(NAME Install.PythonBy_${_how}
             COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/install/python_package.py ${_how}
                     ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    # pip's backend runs the set-up script, which reconfigures this build
    # tree: never beside another test that installs from it.
    set_tests_properties(Install.PythonBy_${_how} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                         RESOURCE_LOCK cutfold_build_tree)
  endforeach()
endif()

# The Python module's tests (pytest, Debian's python3-pytest).
if(CUTFOLD_BUILD_PYTHON)
  add_test(NAME Python.Pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(Python.Pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CUTFOLD_CLI=$<TARGET_FILE:cutfold_cli>;CUTFOLD_DATA_DIR=${CUTFOLD_DATA_DIR}")
endif()

# The viewer pages of texture, patch, morph and certify in headless Chromium
# (Debian's chromium; skipped, saying so, when it is not installed).
add_test(NAME Viewer.PagesRenderInChromium
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/viewer/check_pages.py $<TARGET_FILE:cutfold_cli>
                 ${CUTFOLD_DATA_DIR})
set_tests_properties(Viewer.PagesRenderInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
