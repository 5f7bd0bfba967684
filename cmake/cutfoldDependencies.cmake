# The libraries cutfold links that ship no CMake package of their own (GMP,
# MPFR, SuiteSparse's CHOLMOD and UMFPACK), found by name on this machine and
# given imported targets: cutfold::gmp, cutfold::gmpxx, cutfold::mpfr,
# cutfold::cholmod, cutfold::umfpack. The build includes this file, and so
# does the installed package (cutfoldConfig.cmake), so that the package names
# these targets rather than the build machine's paths: a prefix copied
# elsewhere, or used on another machine, finds them again.
include_guard(GLOBAL)
foreach(_cutfold_lib gmp gmpxx mpfr cholmod umfpack)
  string(TOUPPER ${_cutfold_lib} _cutfold_var)
  find_library(${_cutfold_var}_LIBRARY ${_cutfold_lib})
  if(NOT ${_cutfold_var}_LIBRARY)
    set(_cutfold_missing "${_cutfold_missing} ${_cutfold_lib}")
    continue()
  endif()
  if(NOT TARGET cutfold::${_cutfold_lib})
    add_library(cutfold::${_cutfold_lib} UNKNOWN IMPORTED)
    set_target_properties(cutfold::${_cutfold_lib} PROPERTIES IMPORTED_LOCATION "${${_cutfold_var}_LIBRARY}")
  endif()
endforeach()
if(_cutfold_missing)
  set(_cutfold_message "cutfold needs the libraries${_cutfold_missing} (Debian: libgmp-dev, libmpfr-dev, libsuitesparse-dev)")
  if(CMAKE_FIND_PACKAGE_NAME)  # inside find_package(cutfold): let it fail
    set(${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)
    set(${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE "${_cutfold_message}")
  else()
    message(FATAL_ERROR "${_cutfold_message}")
  endif()
endif()
