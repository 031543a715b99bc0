# SPDX-License-Identifier: GPL-3.0-or-later
# The Debian package: `cpack -G DEB` in a build folder (scripts/package does
# it all; docs/PACKAGING.md) makes dcurves_VERSION_ARCH.deb, one package
# "dcurves" holding the whole install tree under /usr. Depends comes from
# dpkg-shlibdeps; cmake/DebianStaging.cmake adds what Debian policy wants to
# the staged tree (copyright, changelog, compressed manual and documents,
# the zsh completion in Debian's folder).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dcurves)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
  OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(DCURVES_PACKAGE_MAINTAINER "dcurves maintainers <maintainers@dcurves.invalid>" CACHE STRING
  "The Debian package's Maintainer field (Name <address>)")
set(DCURVES_PACKAGE_HOMEPAGE "" CACHE STRING "The Debian package's Homepage field (none if empty)")

execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _dcurves_arch
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(_dcurves_arch)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_dcurves_arch})
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # dcurves_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${DCURVES_PACKAGE_MAINTAINER}")
if(DCURVES_PACKAGE_HOMEPAGE)
  set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${DCURVES_PACKAGE_HOMEPAGE}")
endif()
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "diffusion curves: vector images rendered by a Poisson solve")
# The long description: lines under 80 columns, an empty line between
# paragraphs (CPack writes it as " .").
string(JOIN "\n" CPACK_PACKAGE_DESCRIPTION
  "Diffusion curves are vector images whose curves carry a colour on each"
  "side and a blur; the picture is the smooth diffusion of those colours,"
  "rendered by solving a Poisson equation between the curves."
  ""
  "This package holds the dcurves command-line program (render, convert,"
  "vectorize photos, animate, stylize), its plugins, the C and C++ libraries"
  "with their headers, CMake and pkg-config files, the Python module where"
  "it is built, and an Inkscape extension.")

# Depends: dpkg-shlibdeps finds the packages of the libraries the programs,
# libraries and plugins link (libopencv-*, libopenimageio*, libc6, ...).
# Written here are only the dependencies no ELF file shows: the Python
# module's interpreter and numpy.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(DCURVES_PYTHON)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy")
endif()
# glm: the C++ headers and the CMake package (find_dependency) use it.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libglm-dev")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "inkscape")
# DEBIAN/shlibs for the libraries (libdcurves_core 0.1 dcurves (>= 0.1.0))
# and the ldconfig trigger.
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")
file(WRITE ${PROJECT_BINARY_DIR}/debian/triggers "activate-noawait ldconfig\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/triggers)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# Read by cmake/DebianStaging.cmake when CPack runs it.
set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/cmake/DebianStaging.cmake)
set(CPACK_DCURVES_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(CPACK_DCURVES_DOCDIR ${CMAKE_INSTALL_DOCDIR})
set(CPACK_DCURVES_MANDIR ${CMAKE_INSTALL_MANDIR})
set(CPACK_DCURVES_BINDIR ${CMAKE_INSTALL_BINDIR})
set(CPACK_DCURVES_DATADIR ${CMAKE_INSTALL_DATADIR})
include(CPack)
