#[=======================================================================[.rst:
FindSuiteSparse
---------------

Finds SuiteSparse libraries that ship without CMake config or pkg-config
files (e.g. Debian 12's SuiteSparse 5.12).

Components: ``CHOLMOD``, ``KLU``, ``UMFPACK``, ``AMD``, ``COLAMD``, ``CAMD``,
``CCOLAMD``, ``BTF``, ``SuiteSparse_config``. ``SuiteSparse_config`` is always
searched for and required; the dependencies of a requested component are
searched for as well. Without ``COMPONENTS`` all components are searched for
(only ``SuiteSparse_config`` is then required).

Imported targets (IMPORTED UNKNOWN, created for each component found):

``SuiteSparse::<Component>``, e.g. ``SuiteSparse::CHOLMOD``,
``SuiteSparse::SuiteSparse_config``. Each carries its header directory
(``/usr/include/suitesparse`` on Debian, because Eigen's CholmodSupport etc.
include ``<cholmod.h>`` directly) and links its dependencies:

* CHOLMOD -> AMD COLAMD CAMD CCOLAMD SuiteSparse_config
* KLU     -> AMD COLAMD BTF SuiteSparse_config
* UMFPACK -> AMD CHOLMOD SuiteSparse_config
* AMD, COLAMD, CAMD, CCOLAMD, BTF -> SuiteSparse_config

Result variables: ``SuiteSparse_FOUND``, ``SuiteSparse_VERSION`` (from
``SuiteSparse_config.h``), ``SuiteSparse_<C>_FOUND``,
``SuiteSparse_<C>_INCLUDE_DIR``, ``SuiteSparse_<C>_LIBRARY`` (cache),
``SuiteSparse_INCLUDE_DIRS``, ``SuiteSparse_LIBRARIES`` (found requested
components and their dependencies).

Hints: ``SuiteSparse_ROOT``, ``CMAKE_PREFIX_PATH``.
#]=======================================================================]

set(_ss_all_components CHOLMOD KLU UMFPACK AMD COLAMD CAMD CCOLAMD BTF SuiteSparse_config)

# header / library names
set(_ss_header_CHOLMOD cholmod.h)
set(_ss_header_KLU klu.h)
set(_ss_header_UMFPACK umfpack.h)
set(_ss_header_AMD amd.h)
set(_ss_header_COLAMD colamd.h)
set(_ss_header_CAMD camd.h)
set(_ss_header_CCOLAMD ccolamd.h)
set(_ss_header_BTF btf.h)
set(_ss_header_SuiteSparse_config SuiteSparse_config.h)

set(_ss_lib_CHOLMOD cholmod)
set(_ss_lib_KLU klu)
set(_ss_lib_UMFPACK umfpack)
set(_ss_lib_AMD amd)
set(_ss_lib_COLAMD colamd)
set(_ss_lib_CAMD camd)
set(_ss_lib_CCOLAMD ccolamd)
set(_ss_lib_BTF btf)
set(_ss_lib_SuiteSparse_config suitesparseconfig)

# direct dependencies
set(_ss_deps_CHOLMOD AMD COLAMD CAMD CCOLAMD SuiteSparse_config)
set(_ss_deps_KLU AMD COLAMD BTF SuiteSparse_config)
set(_ss_deps_UMFPACK AMD CHOLMOD SuiteSparse_config)
set(_ss_deps_AMD SuiteSparse_config)
set(_ss_deps_COLAMD SuiteSparse_config)
set(_ss_deps_CAMD SuiteSparse_config)
set(_ss_deps_CCOLAMD SuiteSparse_config)
set(_ss_deps_BTF SuiteSparse_config)
set(_ss_deps_SuiteSparse_config "")

# --- which components --------------------------------------------------------
if(SuiteSparse_FIND_COMPONENTS)
  set(_ss_requested "")
  foreach(_c IN LISTS SuiteSparse_FIND_COMPONENTS)
    if(_c IN_LIST _ss_all_components)
      list(APPEND _ss_requested ${_c})
    else()
      # Reported as a missing component by find_package_handle_standard_args.
      set(SuiteSparse_${_c}_FOUND FALSE)
      if(NOT SuiteSparse_FIND_QUIETLY)
        message(STATUS "FindSuiteSparse: unknown component '${_c}' "
                       "(known: ${_ss_all_components})")
      endif()
    endif()
  endforeach()
  # SuiteSparse_config is always needed.
  if(NOT SuiteSparse_config IN_LIST _ss_requested)
    list(APPEND _ss_requested SuiteSparse_config)
  endif()
  set(SuiteSparse_FIND_REQUIRED_SuiteSparse_config TRUE)
else()
  set(_ss_requested ${_ss_all_components})
  foreach(_c IN LISTS _ss_all_components)
    set(SuiteSparse_FIND_REQUIRED_${_c} FALSE)
  endforeach()
  set(SuiteSparse_FIND_REQUIRED_SuiteSparse_config TRUE)
endif()

# transitive closure of the dependencies
set(_ss_search ${_ss_requested})
set(_ss_changed TRUE)
while(_ss_changed)
  set(_ss_changed FALSE)
  foreach(_c IN LISTS _ss_search)
    foreach(_d IN LISTS _ss_deps_${_c})
      if(NOT _d IN_LIST _ss_search)
        list(APPEND _ss_search ${_d})
        set(_ss_changed TRUE)
      endif()
    endforeach()
  endforeach()
endwhile()

# --- search --------------------------------------------------------------------
foreach(_c IN LISTS _ss_search)
  find_path(SuiteSparse_${_c}_INCLUDE_DIR
    NAMES ${_ss_header_${_c}}
    PATH_SUFFIXES suitesparse
    DOC "SuiteSparse ${_c} include directory")
  find_library(SuiteSparse_${_c}_LIBRARY
    NAMES ${_ss_lib_${_c}} lib${_ss_lib_${_c}}
    DOC "SuiteSparse ${_c} library")
  mark_as_advanced(SuiteSparse_${_c}_INCLUDE_DIR SuiteSparse_${_c}_LIBRARY)
  if(SuiteSparse_${_c}_INCLUDE_DIR AND SuiteSparse_${_c}_LIBRARY)
    set(SuiteSparse_${_c}_FOUND TRUE)
  else()
    set(SuiteSparse_${_c}_FOUND FALSE)
  endif()
endforeach()

# A component only counts as found if all of its dependencies were found.
# _ss_search is ordered requested-first; iterate to a fixed point.
set(_ss_changed TRUE)
while(_ss_changed)
  set(_ss_changed FALSE)
  foreach(_c IN LISTS _ss_search)
    if(SuiteSparse_${_c}_FOUND)
      foreach(_d IN LISTS _ss_deps_${_c})
        if(NOT SuiteSparse_${_d}_FOUND)
          set(SuiteSparse_${_c}_FOUND FALSE)
          set(_ss_changed TRUE)
        endif()
      endforeach()
    endif()
  endforeach()
endwhile()

# --- version -------------------------------------------------------------------
unset(SuiteSparse_VERSION)
if(SuiteSparse_SuiteSparse_config_INCLUDE_DIR AND
   EXISTS "${SuiteSparse_SuiteSparse_config_INCLUDE_DIR}/SuiteSparse_config.h")
  file(STRINGS "${SuiteSparse_SuiteSparse_config_INCLUDE_DIR}/SuiteSparse_config.h"
       _ss_version_lines
       REGEX "^#define[ \t]+SUITESPARSE_(MAIN|SUB|SUBSUB)_VERSION[ \t]+[0-9]+")
  foreach(_part MAIN SUB SUBSUB)
    set(_ss_v_${_part} "")
    foreach(_line IN LISTS _ss_version_lines)
      if(_line MATCHES "^#define[ \t]+SUITESPARSE_${_part}_VERSION[ \t]+([0-9]+)")
        set(_ss_v_${_part} "${CMAKE_MATCH_1}")
      endif()
    endforeach()
  endforeach()
  if(NOT _ss_v_MAIN STREQUAL "" AND NOT _ss_v_SUB STREQUAL "")
    set(SuiteSparse_VERSION "${_ss_v_MAIN}.${_ss_v_SUB}")
    if(NOT _ss_v_SUBSUB STREQUAL "")
      string(APPEND SuiteSparse_VERSION ".${_ss_v_SUBSUB}")
    endif()
  endif()
  unset(_ss_version_lines)
  unset(_ss_v_MAIN)
  unset(_ss_v_SUB)
  unset(_ss_v_SUBSUB)
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_SuiteSparse_config_LIBRARY
                SuiteSparse_SuiteSparse_config_INCLUDE_DIR
  VERSION_VAR SuiteSparse_VERSION
  HANDLE_COMPONENTS)

# --- imported targets ------------------------------------------------------------
# Create dependencies first (reverse of _ss_search is not guaranteed to be
# topological, so use a fixed dependency order).
set(_ss_target_order SuiteSparse_config AMD COLAMD CAMD CCOLAMD BTF CHOLMOD KLU UMFPACK)
set(SuiteSparse_INCLUDE_DIRS "")
set(SuiteSparse_LIBRARIES "")
foreach(_c IN LISTS _ss_target_order)
  if(_c IN_LIST _ss_search AND SuiteSparse_${_c}_FOUND)
    list(APPEND SuiteSparse_INCLUDE_DIRS "${SuiteSparse_${_c}_INCLUDE_DIR}")
    list(APPEND SuiteSparse_LIBRARIES "${SuiteSparse_${_c}_LIBRARY}")
    if(NOT TARGET SuiteSparse::${_c})
      add_library(SuiteSparse::${_c} UNKNOWN IMPORTED)
      set(_ss_link "")
      foreach(_d IN LISTS _ss_deps_${_c})
        list(APPEND _ss_link SuiteSparse::${_d})
      endforeach()
      set_target_properties(SuiteSparse::${_c} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${_c}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_${_c}_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${_ss_link}")
    endif()
  endif()
endforeach()
list(REMOVE_DUPLICATES SuiteSparse_INCLUDE_DIRS)
list(REVERSE SuiteSparse_LIBRARIES)  # dependents before dependencies for static linking

unset(_ss_all_components)
unset(_ss_requested)
unset(_ss_search)
unset(_ss_changed)
unset(_ss_target_order)
unset(_ss_link)
unset(_c)
unset(_d)
unset(_part)
unset(_line)
