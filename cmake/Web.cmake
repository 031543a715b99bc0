# SPDX-License-Identifier: GPL-3.0-or-later
# The browser build (web/, docs/WEB.md) inside the native one: web/ is its
# own CMake project with emscripten's toolchain, built here twice as external
# projects, build/web/ and build/web-mt/, into build/web/dist/ (dcurves.mjs,
# dcurves.wasm, dcurves-mt.wasm, the viewer and <dc-image>), and tested in
# headless Chromium (tests/web/, ctest -L web).
#
# DCURVES_WEB is on by default where Debian's emscripten (emcmake) and the
# sources scripts/setup unpacks (pugixml, zlib in DCURVES_WEB_DEPS) are
# present, except in sanitizer and fuzzing builds.
find_program(DCURVES_EMCMAKE emcmake)
set(DCURVES_WEB_DEPS "$ENV{HOME}/.cache/dcurves/web-src" CACHE PATH
  "Unpacked Debian sources of pugixml and zlib for the browser build (scripts/setup)")
if(DEFINED ENV{DCURVES_DATA})
  set(_web_deps_default "$ENV{DCURVES_DATA}/web-src")
  if(EXISTS "${_web_deps_default}" AND NOT EXISTS "${DCURVES_WEB_DEPS}")
    set(DCURVES_WEB_DEPS "${_web_deps_default}" CACHE PATH "" FORCE)
  endif()
endif()
file(GLOB _web_pugi LIST_DIRECTORIES true "${DCURVES_WEB_DEPS}/pugixml-*/src")
if(DCURVES_EMCMAKE AND _web_pugi AND NOT DCURVES_SANITIZE AND NOT DCURVES_FUZZ)
  set(DCURVES_WEB_DEFAULT ON)
else()
  set(DCURVES_WEB_DEFAULT OFF)
endif()
option(DCURVES_WEB "Build the WebAssembly module and pages (web/; needs emscripten)" ${DCURVES_WEB_DEFAULT})
if(DCURVES_WEB)
  if(NOT DCURVES_EMCMAKE)
    message(FATAL_ERROR "DCURVES_WEB needs emscripten (Debian: apt-get install emscripten; scripts/setup)")
  endif()
  include(ExternalProject)
  set(_web_args -G ${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=Release -DDCURVES_WEB_DEPS=${DCURVES_WEB_DEPS})
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    list(APPEND _web_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -DCMAKE_C_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  # Its sources are this tree's core/, format/, raster/ and web/: web/'s own
  # build decides what is out of date (BUILD_ALWAYS).
  set(DCURVES_WEB_DIST ${PROJECT_BINARY_DIR}/web/dist CACHE INTERNAL "")
  # Two builds into one dist/: dcurves.wasm (one thread; with the pages) and
  # dcurves-mt.wasm (WebAssembly threads).
  ExternalProject_Add(dcurves_web
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/web
    BINARY_DIR ${PROJECT_BINARY_DIR}/web
    CONFIGURE_COMMAND ${DCURVES_EMCMAKE} ${CMAKE_COMMAND} -S <SOURCE_DIR> -B <BINARY_DIR> ${_web_args}
      -DDCURVES_WEB_DIST=${DCURVES_WEB_DIST}
    BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR>
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    CONFIGURE_HANDLED_BY_BUILD ON)
  ExternalProject_Add(dcurves_web_mt
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/web
    BINARY_DIR ${PROJECT_BINARY_DIR}/web-mt
    CONFIGURE_COMMAND ${DCURVES_EMCMAKE} ${CMAKE_COMMAND} -S <SOURCE_DIR> -B <BINARY_DIR> ${_web_args}
      -DDCURVES_WEB_DIST=${DCURVES_WEB_DIST} -DDCURVES_WEB_THREADS=ON -DDCURVES_WEB_PAGES=OFF
    BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR>
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    CONFIGURE_HANDLED_BY_BUILD ON)
endif()
