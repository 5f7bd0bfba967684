# The library's stages as CMake targets, from cmake/layers.txt.
#
# For each stage with sources (src/STAGE/*.cpp, or src/STAGE.cpp): an object
# library cutfold_obj_STAGE, compiled once. CUTFOLD_LAYER_OBJECTS collects
# their objects for the one `cutfold` library.
#
# CUTFOLD_CHECK_LAYERS (on by default): per stage, a static library
# cutfold_layer_STAGE of its objects linking only the stages cmake/layers.txt
# lets it use, and a probe executable cutfold_layer_probe_STAGE that links
# that library whole. A symbol a stage takes from a stage it may not use
# is then an undefined reference, and the build fails naming it. (The
# include checker, scripts/check_layers.py, reads the same table.)
option(CUTFOLD_CHECK_LAYERS "Link a probe per stage against only the stages it may use" ON)

file(STRINGS ${CMAKE_SOURCE_DIR}/cmake/layers.txt _layer_lines)
set(CUTFOLD_LAYERS "")
foreach(_line IN LISTS _layer_lines)
  string(REGEX REPLACE "#.*" "" _line "${_line}")
  string(STRIP "${_line}" _line)
  if(_line STREQUAL "")
    continue()
  endif()
  string(FIND "${_line}" ":" _colon)
  string(SUBSTRING "${_line}" 0 ${_colon} _name)
  math(EXPR _rest "${_colon} + 1")
  string(SUBSTRING "${_line}" ${_rest} -1 _deps)
  string(STRIP "${_deps}" _deps)
  separate_arguments(_deps UNIX_COMMAND "${_deps}")
  list(APPEND CUTFOLD_LAYERS ${_name})
  set(_layer_deps_${_name} ${_deps})
endforeach()

# The stages built into the library (the Python module and the command are
# targets of their own).
set(CUTFOLD_LAYER_OBJECTS "")
set(_library_layers "")
foreach(_name IN LISTS CUTFOLD_LAYERS)
  if(_name STREQUAL "python" OR _name STREQUAL "cli")
    continue()
  endif()
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${_name}/*.cpp)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${_name}.cpp)
    list(APPEND _sources ${CMAKE_SOURCE_DIR}/src/${_name}.cpp)
  endif()
  list(SORT _sources)
  if(NOT _sources)
    continue()  # a stage of headers only
  endif()
  add_library(cutfold_obj_${_name} OBJECT ${_sources})
  set_target_properties(cutfold_obj_${_name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(cutfold_obj_${_name} PRIVATE ${CMAKE_SOURCE_DIR}/include ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(cutfold_obj_${_name} PRIVATE ${CUTFOLD_THIRD_PARTY})
  list(APPEND CUTFOLD_LAYER_OBJECTS $<TARGET_OBJECTS:cutfold_obj_${_name}>)
  list(APPEND _library_layers ${_name})
  set(_layer_has_sources_${_name} ON)
endforeach()

if(CUTFOLD_CHECK_LAYERS AND CMAKE_VERSION VERSION_GREATER_EQUAL 3.24)
  file(WRITE ${CMAKE_BINARY_DIR}/cutfold_layer_probe.cpp
       "// Links one stage whole against the stages it may use (cmake/layers.cmake).\nint main() { return 0; }\n")
  # Per stage a link target: its objects (none for a stage of headers only)
  # and, publicly, the stages it may use.
  foreach(_name IN LISTS CUTFOLD_LAYERS)
    if(_name STREQUAL "python" OR _name STREQUAL "cli")
      continue()
    endif()
    if(_layer_has_sources_${_name})
      add_library(cutfold_layer_${_name} STATIC $<TARGET_OBJECTS:cutfold_obj_${_name}>)
      set(_kind PUBLIC)
    else()
      add_library(cutfold_layer_${_name} INTERFACE)
      set(_kind INTERFACE)
    endif()
    foreach(_dep IN LISTS _layer_deps_${_name})
      target_link_libraries(cutfold_layer_${_name} ${_kind} cutfold_layer_${_dep})
    endforeach()
    # After every stage on the link line: what the stages use from outside.
    target_link_libraries(cutfold_layer_${_name} ${_kind} ${CUTFOLD_THIRD_PARTY})
  endforeach()
  foreach(_name IN LISTS _library_layers)
    add_executable(cutfold_layer_probe_${_name} ${CMAKE_BINARY_DIR}/cutfold_layer_probe.cpp)
    target_link_libraries(cutfold_layer_probe_${_name} PRIVATE
                          "$<LINK_LIBRARY:WHOLE_ARCHIVE,cutfold_layer_${_name}>")
    set_target_properties(cutfold_layer_probe_${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          ${CMAKE_BINARY_DIR}/layer_probes)
  endforeach()
endif()
