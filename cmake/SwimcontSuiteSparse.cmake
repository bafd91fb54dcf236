# SuiteSparse's KLU and UMFPACK (core/sparse_linear_solver.cpp) with the libraries they link
# (BTF, AMD, COLAMD, SuiteSparse_config), as one imported target, swimcont::suitesparse.
# Included by this tree's CMakeLists.txt and by the installed swimcontConfig.cmake (component
# api), so that the installed swimcont::core names this target and never a path found when
# swimcont was built: the consumer's machine finds the libraries again. By header and library
# name because Debian's SuiteSparse 5 ships no CMake package.
# Sets SWIMCONT_SUITESPARSE_FOUND and, when false, SWIMCONT_SUITESPARSE_MISSING (what was not found).
if(TARGET swimcont::suitesparse)
  set(SWIMCONT_SUITESPARSE_FOUND TRUE)
  return()
endif()
set(SWIMCONT_SUITESPARSE_MISSING "")
find_path(SWIMCONT_SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
if(NOT SWIMCONT_SUITESPARSE_INCLUDE_DIR)
  list(APPEND SWIMCONT_SUITESPARSE_MISSING umfpack.h)
endif()
set(_swimcont_suitesparse_libraries "")
foreach(_name klu umfpack btf amd colamd suitesparseconfig)  # the order they link in
  string(TOUPPER "${_name}" _variable)
  find_library(SWIMCONT_${_variable}_LIBRARY ${_name})
  if(SWIMCONT_${_variable}_LIBRARY)
    list(APPEND _swimcont_suitesparse_libraries "${SWIMCONT_${_variable}_LIBRARY}")
  else()
    list(APPEND SWIMCONT_SUITESPARSE_MISSING "lib${_name}")
  endif()
endforeach()
if(SWIMCONT_SUITESPARSE_MISSING)
  set(SWIMCONT_SUITESPARSE_FOUND FALSE)
else()
  set(SWIMCONT_SUITESPARSE_FOUND TRUE)
  add_library(swimcont::suitesparse INTERFACE IMPORTED)
  set_target_properties(swimcont::suitesparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SWIMCONT_SUITESPARSE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_swimcont_suitesparse_libraries}")
endif()
unset(_swimcont_suitesparse_libraries)
unset(_name)
unset(_variable)
