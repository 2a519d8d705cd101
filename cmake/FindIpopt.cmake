#[=======================================================================[.rst:
FindIpopt
---------

Finds the Ipopt interior-point NLP solver (3.11 ``include/coin`` and
3.14 ``include/coin-or`` layouts).

pkg-config (``ipopt.pc``) is used only as a search *hint*; no
``PkgConfig::`` target is created, so nothing pkg-config specific can leak
into an exported target set. ``libipopt.so`` records its own dependencies
(MUMPS, LAPACK, ...), so the single library is enough for shared builds.

Imported target
^^^^^^^^^^^^^^^

``mintime::ipopt``
  IMPORTED UNKNOWN library. Its include directory is the folder that contains
  ``IpTNLP.hpp`` (so ``#include <IpTNLP.hpp>`` works for both layouts); as an
  imported target's include directory it is passed to consumers as a SYSTEM
  include (``-isystem``). Carries the compile definition ``HAVE_CSTDDEF``
  (required by the 3.11 headers, harmless for newer ones).

Result variables
^^^^^^^^^^^^^^^^

``Ipopt_FOUND``, ``Ipopt_VERSION``, ``Ipopt_INCLUDE_DIR`` (cache),
``Ipopt_LIBRARY`` (cache), ``Ipopt_INCLUDE_DIRS``, ``Ipopt_LIBRARIES``.

Hints: ``Ipopt_ROOT`` (CMake >= 3.12), ``CMAKE_PREFIX_PATH``.
#]=======================================================================]

find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  # Hint only: deliberately no IMPORTED_TARGET.
  pkg_check_modules(PC_Ipopt QUIET ipopt)
endif()

find_path(Ipopt_INCLUDE_DIR
  NAMES IpTNLP.hpp
  HINTS ${PC_Ipopt_INCLUDEDIR} ${PC_Ipopt_INCLUDE_DIRS}
  PATH_SUFFIXES coin-or coin
  DOC "Directory containing IpTNLP.hpp")

find_library(Ipopt_LIBRARY
  NAMES ipopt libipopt ipopt-3
  HINTS ${PC_Ipopt_LIBDIR} ${PC_Ipopt_LIBRARY_DIRS}
  DOC "Ipopt library")

# --- version ---------------------------------------------------------------
unset(Ipopt_VERSION)
if(Ipopt_INCLUDE_DIR AND EXISTS "${Ipopt_INCLUDE_DIR}/IpoptConfig.h")
  file(STRINGS "${Ipopt_INCLUDE_DIR}/IpoptConfig.h" _ipopt_version_lines
       REGEX "^#define[ \t]+IPOPT_VERSION(_MAJOR|_MINOR|_RELEASE)?[ \t]+")
  set(_ipopt_major "")
  set(_ipopt_minor "")
  set(_ipopt_release "")
  set(_ipopt_string "")
  foreach(_line IN LISTS _ipopt_version_lines)
    if(_line MATCHES "^#define[ \t]+IPOPT_VERSION_MAJOR[ \t]+([0-9]+)")
      set(_ipopt_major "${CMAKE_MATCH_1}")
    elseif(_line MATCHES "^#define[ \t]+IPOPT_VERSION_MINOR[ \t]+([0-9]+)")
      set(_ipopt_minor "${CMAKE_MATCH_1}")
    elseif(_line MATCHES "^#define[ \t]+IPOPT_VERSION_RELEASE[ \t]+([0-9]+)")
      set(_ipopt_release "${CMAKE_MATCH_1}")
    elseif(_line MATCHES "^#define[ \t]+IPOPT_VERSION[ \t]+\"([^\"]*)\"")
      set(_ipopt_string "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  if(NOT _ipopt_major STREQUAL "" AND NOT _ipopt_minor STREQUAL "")
    set(Ipopt_VERSION "${_ipopt_major}.${_ipopt_minor}")
    if(NOT _ipopt_release STREQUAL "")
      string(APPEND Ipopt_VERSION ".${_ipopt_release}")
    endif()
  elseif(_ipopt_string MATCHES "^([0-9]+(\\.[0-9]+)*)")
    # e.g. "3.11.9" or "3.12trunk"
    set(Ipopt_VERSION "${CMAKE_MATCH_1}")
  endif()
  unset(_ipopt_version_lines)
  unset(_ipopt_major)
  unset(_ipopt_minor)
  unset(_ipopt_release)
  unset(_ipopt_string)
  unset(_line)
endif()
if(NOT Ipopt_VERSION AND PC_Ipopt_VERSION)
  set(Ipopt_VERSION "${PC_Ipopt_VERSION}")
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Ipopt
  REQUIRED_VARS Ipopt_LIBRARY Ipopt_INCLUDE_DIR
  VERSION_VAR Ipopt_VERSION)

mark_as_advanced(Ipopt_INCLUDE_DIR Ipopt_LIBRARY)

if(Ipopt_FOUND)
  set(Ipopt_INCLUDE_DIRS "${Ipopt_INCLUDE_DIR}")
  set(Ipopt_LIBRARIES "${Ipopt_LIBRARY}")
  if(NOT TARGET mintime::ipopt)
    add_library(mintime::ipopt UNKNOWN IMPORTED)
    # Imported targets' INTERFACE_INCLUDE_DIRECTORIES are used as SYSTEM
    # includes by consumers (unless NO_SYSTEM_FROM_IMPORTED is set), which
    # keeps Ipopt's unused-parameter warnings out of -Wextra -Werror builds.
    set_target_properties(mintime::ipopt PROPERTIES
      IMPORTED_LOCATION "${Ipopt_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${Ipopt_INCLUDE_DIR}"
      INTERFACE_COMPILE_DEFINITIONS "HAVE_CSTDDEF")
  endif()
endif()
