# SPDX-License-Identifier: GPL-3.0-or-later
# The browser build: dcurves::core, dcurves::format and dcurves::raster
# compiled to WebAssembly with Debian's emscripten, plus web/dcurves_web.cpp
# (the exported functions) and web/dcurves.mjs (the ES module users import).
# No OpenImageIO, OpenCV or CGAL.
#
#   emcmake cmake -S web -B build-web -DDCURVES_WEB_DEPS=~/.cache/dcurves/web-src
#   cmake --build build-web          # build-web/dist/: dcurves.mjs, dcurves_core.mjs,
#                                    # dcurves.wasm, viewer.html, dc-image.mjs, …
#   emcmake cmake -S web -B build-web-mt -DDCURVES_WEB_THREADS=ON \
#     -DDCURVES_WEB_PAGES=OFF -DDCURVES_WEB_DIST=$PWD/build-web/dist
#   cmake --build build-web-mt       # + dcurves-mt.wasm, dcurves_core_mt*.
#
# The top-level build does this itself when emcmake is found
# (DCURVES_WEB, cmake/Web.cmake). pugixml and zlib have no wasm build in
# Debian: DCURVES_WEB_DEPS holds their Debian source packages, unpacked by
# scripts/setup (apt-get source pugixml zlib).
cmake_minimum_required(VERSION 3.22)
get_filename_component(DCURVES_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
file(STRINGS ${DCURVES_ROOT}/CMakeLists.txt _project_line REGEX "^project\\(dcurves VERSION")
string(REGEX REPLACE ".*VERSION ([0-9.]+).*" "\\1" DCURVES_VERSION "${_project_line}")
project(dcurves_web VERSION ${DCURVES_VERSION} LANGUAGES C CXX)
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ is built with emscripten: emcmake cmake -S web -B build-web")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 everywhere (CMake's Release default), WebAssembly SIMD for the kernels
# GCC/Clang vectorize natively (Chromium ≥ 91, Firefox ≥ 89, Safari ≥ 16.4).
add_compile_options(-msimd128 -Wall -Wextra -Wno-unused-parameter)
# Two builds of the same sources: one thread (dcurves.wasm, any page), and
# with WebAssembly threads (dcurves-mt.wasm: SharedArrayBuffer, so only in
# cross-origin-isolated pages; dcurves.mjs picks it there). Threads change
# the code (atomics, shared memory): each is its own build folder.
option(DCURVES_WEB_THREADS "Build the threaded module (dcurves-mt.wasm) instead of the single-thread one" OFF)
set(DCURVES_WEB_DIST ${CMAKE_BINARY_DIR}/dist CACHE PATH "Where the module and the pages go")
option(DCURVES_WEB_PAGES "Copy the ES module and the pages into DCURVES_WEB_DIST" ON)
if(DCURVES_WEB_THREADS)
  add_compile_options(-pthread)
  set(_core_name dcurves_core_mt)
  set(_wasm_name dcurves-mt.wasm)
else()
  set(_core_name dcurves_core)
  set(_wasm_name dcurves.wasm)
endif()

set(DCURVES_WEB_DEPS "$ENV{HOME}/.cache/dcurves/web-src" CACHE PATH
  "Unpacked Debian sources of pugixml and zlib (scripts/setup)")
file(GLOB _pugi_dirs LIST_DIRECTORIES true ${DCURVES_WEB_DEPS}/pugixml-*)
file(GLOB _zlib_dirs LIST_DIRECTORIES true ${DCURVES_WEB_DEPS}/zlib-*)
list(FILTER _pugi_dirs EXCLUDE REGEX "\\.(gz|xz|dsc)$")
list(FILTER _zlib_dirs EXCLUDE REGEX "\\.(gz|xz|bz2|dsc)$")
if(NOT _pugi_dirs OR NOT _zlib_dirs)
  message(FATAL_ERROR "web: no pugixml-*/ and zlib-*/ sources in ${DCURVES_WEB_DEPS} (run scripts/setup)")
endif()
list(GET _pugi_dirs 0 PUGIXML_SRC)
list(GET _zlib_dirs 0 ZLIB_SRC)

# ---- The two C/C++ libraries Debian ships only for the host --------------
add_library(dcv_pugixml STATIC ${PUGIXML_SRC}/src/pugixml.cpp)
target_include_directories(dcv_pugixml SYSTEM PUBLIC ${PUGIXML_SRC}/src)
add_library(pugixml::pugixml ALIAS dcv_pugixml)
add_library(dcv_zlib STATIC
  ${ZLIB_SRC}/adler32.c ${ZLIB_SRC}/crc32.c ${ZLIB_SRC}/deflate.c ${ZLIB_SRC}/inflate.c
  ${ZLIB_SRC}/inffast.c ${ZLIB_SRC}/inftrees.c ${ZLIB_SRC}/trees.c ${ZLIB_SRC}/zutil.c)
target_include_directories(dcv_zlib SYSTEM PUBLIC ${ZLIB_SRC})
target_compile_options(dcv_zlib PRIVATE -w)
target_compile_definitions(dcv_zlib PRIVATE HAVE_UNISTD_H)
add_library(ZLIB::ZLIB ALIAS dcv_zlib)

# ---- Header-only libraries from Debian's host packages -------------------
# Their folders hold only their own headers except /usr/include itself (the
# host's libc lives there too): GLM is reached through a folder holding a
# link to it alone.
find_path(DCURVES_EIGEN_DIR Eigen/Core PATHS /usr/include/eigen3 NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
find_path(DCURVES_GLM_DIR glm/glm.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
if(NOT DCURVES_EIGEN_DIR OR NOT DCURVES_GLM_DIR)
  message(FATAL_ERROR "web: needs Debian's libeigen3-dev and libglm-dev headers")
endif()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/glm-include)
file(CREATE_LINK ${DCURVES_GLM_DIR}/glm ${CMAKE_BINARY_DIR}/glm-include/glm SYMBOLIC)
add_library(dcv_glm INTERFACE)
target_include_directories(dcv_glm SYSTEM INTERFACE ${CMAKE_BINARY_DIR}/glm-include)
add_library(glm::glm ALIAS dcv_glm)
add_library(dcv_eigen INTERFACE)
target_include_directories(dcv_eigen SYSTEM INTERFACE ${DCURVES_EIGEN_DIR})
add_library(Eigen3::Eigen ALIAS dcv_eigen)
# No threads in this build (one thread; dcurves/core/parallel.h runs every
# loop on the caller).
add_library(dcv_threads INTERFACE)
add_library(Threads::Threads ALIAS dcv_threads)

# ---- The modules, from their own CMakeLists ------------------------------
# A reduced dcurves_add_module (cmake/DcurvesModule.cmake): static, nothing
# installed.
function(dcurves_add_module name)
  add_library(dcurves_${name} STATIC ${ARGN})
  add_library(dcurves::${name} ALIAS dcurves_${name})
  target_include_directories(dcurves_${name}
    PUBLIC ${DCURVES_ROOT}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dcurves_${name} PRIVATE DCURVES_BUILDING PUBLIC DCURVES_STATIC)
endfunction()
set(PROJECT_VERSION ${DCURVES_VERSION})
set(CMAKE_INSTALL_FULL_LIBDIR /nonexistent)
add_subdirectory(${DCURVES_ROOT}/core core)
add_subdirectory(${DCURVES_ROOT}/format format)
add_subdirectory(${DCURVES_ROOT}/raster raster)

# ---- dcurves.wasm and its loader ------------------------------------------
# dcurves_core.mjs: emscripten's ES-module factory (MODULARIZE, EXPORT_ES6);
# dcurves.mjs wraps it in the documented API (docs/WEB.md).
add_executable(dcurves_web dcurves_web.cpp)
target_link_libraries(dcurves_web PRIVATE dcurves::raster dcurves::format dcurves::core)
set_target_properties(dcurves_web PROPERTIES OUTPUT_NAME ${_core_name} SUFFIX ".mjs"
  RUNTIME_OUTPUT_DIRECTORY ${DCURVES_WEB_DIST})
target_link_options(dcurves_web PRIVATE
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=DCurvesCore
  -sENVIRONMENT=web,worker
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sINITIAL_MEMORY=32MB
  -sFILESYSTEM=0
  -sEXPORTED_RUNTIME_METHODS=[UTF8ToString,HEAPU8,HEAP32,HEAPF32,HEAPF64,wasmMemory]
  -sEXPORTED_FUNCTIONS=[_malloc,_free]
  -sDISABLE_EXCEPTION_CATCHING=1
  --closure=0)
if(DCURVES_WEB_THREADS)
  # The pool of Web Workers is made at start-up (a thread started later
  # would wait for the caller to return to the event loop): as many as the
  # renderer uses, min(cores, 8) (core/parallel.cpp, kWebMaxThreads).
  target_link_options(dcurves_web PRIVATE -pthread
    "-sPTHREAD_POOL_SIZE=Math.min(navigator.hardwareConcurrency||1,8)" -Wno-pthreads-mem-growth)
endif()
# emcc names the .wasm after the loader; the module is dcurves.wasm.
add_custom_command(TARGET dcurves_web POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E rename ${DCURVES_WEB_DIST}/${_core_name}.wasm ${DCURVES_WEB_DIST}/${_wasm_name})
# The page files travel with the module.
if(DCURVES_WEB_PAGES)
  set(_web_outputs)
  foreach(f dcurves.mjs dc-image.mjs viewer.html viewer.mjs viewer-worker.mjs viewer.css)
    add_custom_command(OUTPUT ${DCURVES_WEB_DIST}/${f}
      COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${DCURVES_WEB_DIST}/${f}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND _web_outputs ${DCURVES_WEB_DIST}/${f})
  endforeach()
  add_custom_target(dcurves_web_files ALL DEPENDS ${_web_outputs})
endif()
# emcc's JS optimizer (-O2 and up) needs acorn: Debian's node-acorn, found
# through NODE_PATH.
set(DCURVES_WEB_NODE_PATH /usr/share/nodejs CACHE PATH "Where Node.js finds acorn (Debian: node-acorn)")
set_target_properties(dcurves_web PROPERTIES
  CXX_LINKER_LAUNCHER "${CMAKE_COMMAND};-E;env;NODE_PATH=${DCURVES_WEB_NODE_PATH}")
target_compile_definitions(dcurves_web PRIVATE DCURVES_WEB_VERSION="${DCURVES_VERSION}")
