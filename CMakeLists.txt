# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.22)
project(dcurves VERSION 0.1.0 DESCRIPTION "Diffusion curves toolkit" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Symbols are hidden unless marked DCURVES_API (include/dcurves/export.h).
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks default to on only when dcurves is the top project.
option(DCURVES_BUILD_TESTS "Build the unit and integration tests" ${PROJECT_IS_TOP_LEVEL})
option(DCURVES_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(DCURVES_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The finite-element renderer (mesh/, thesis ch. 3 §5.2; CGAL). Off gives a
# build without CGAL.
option(DCURVES_WITH_MESH "Build the finite-element mesh module (triangulated FEM renderer, PDF/mesh exports)" ON)
set(DCURVES_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

if(DCURVES_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DCURVES_FUZZ needs clang (CXX=clang++ CC=clang)")
  endif()
  # Coverage instrumentation everywhere; the fuzz executables link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(DCURVES_SANITIZE)
  add_compile_options(-fsanitize=${DCURVES_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DCURVES_SANITIZE})
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wno-unused-parameter)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 warns of std::string's operator+ inlined memcpy (GCC bug 105329).
    add_compile_options(-Wno-restrict)
  endif()
endif()

# Every dependency comes from a Debian package (scripts/setup); no network here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(glm REQUIRED)
find_package(pugixml REQUIRED)
find_package(CLI11 REQUIRED)
# OpenImageIO is looked for by image/ (its plugin only), CGAL by mesh/.
find_package(OpenCV REQUIRED COMPONENTS core imgproc video videoio)
find_package(Threads REQUIRED)
if(DCURVES_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(DCURVES_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
# The Python module (python/): pybind11 on Debian's /usr/bin/python3 (not the
# python3 first on PATH, which may be another one); Python_EXECUTABLE
# chooses another. On by default where pybind11 is found, except in
# sanitizer and fuzzing builds (an instrumented module cannot load into an
# uninstrumented interpreter).
if(NOT DEFINED DCURVES_PYTHON OR DCURVES_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the dcurves module")
  endif()
  find_package(Python 3.7 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
endif()
if(pybind11_FOUND AND NOT DCURVES_SANITIZE AND NOT DCURVES_FUZZ)
  set(DCURVES_PYTHON_DEFAULT ON)
else()
  set(DCURVES_PYTHON_DEFAULT OFF)
endif()
option(DCURVES_PYTHON "Build the Python module dcurves (pybind11)" ${DCURVES_PYTHON_DEFAULT})
if(DCURVES_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "DCURVES_PYTHON needs pybind11 (Debian: apt-get install python3-dev python3-pybind11)")
endif()

# glm's Debian config exports glm::glm; keep one spelling.
if(NOT TARGET glm::glm AND TARGET glm)
  add_library(glm::glm ALIAS glm)
endif()

include(GNUInstallDirs)
# Shared build: an installed tree is relocatable. The executable finds the
# libraries in ../LIBDIR, a library its neighbours in its own folder and a
# plugin (LIBDIR/dcurves/) the libraries one level up (cmake/DcurvesModule.cmake).
if(BUILD_SHARED_LIBS)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
include(cmake/DcurvesModule.cmake)
add_subdirectory(core)
add_subdirectory(image)
add_subdirectory(format)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raster/CMakeLists.txt)
  add_subdirectory(raster)
endif()
# Scale-space structure extraction (thesis ch. 2 §3.1), shared by the
# vectorizer and the abstraction filters.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/structure/CMakeLists.txt)
  add_subdirectory(structure)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vectorize/CMakeLists.txt)
  add_subdirectory(vectorize)
endif()
# Structure-preserving abstraction filters (thesis ch. 2 §3.3, §4).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/convert/CMakeLists.txt)
  add_subdirectory(convert)
endif()
if(DCURVES_WITH_MESH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh/CMakeLists.txt)
  add_subdirectory(mesh)
endif()
# 3D scenes and the dynamic solid textures (Part III ch. 5; CGAL reads the
# meshes; the watercolor style uses dcurves::convert).
if(DCURVES_WITH_MESH AND TARGET dcurves_convert AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene/CMakeLists.txt)
  add_subdirectory(scene)
endif()
# The C API for embedding (needs the vectorizer).
if(TARGET dcurves_vectorize AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capi/CMakeLists.txt)
  add_subdirectory(capi)
endif()
add_subdirectory(cli)
# ---- Install: headers, libraries, the CLI, a CMake package and pkg-config --
# dcurves::dcurves: every module (the C API included).
get_property(DCURVES_MODULE_NAMES GLOBAL PROPERTY DCURVES_MODULES)
add_library(dcurves_all INTERFACE)
set_target_properties(dcurves_all PROPERTIES EXPORT_NAME dcurves)
foreach(m ${DCURVES_MODULE_NAMES})
  target_link_libraries(dcurves_all INTERFACE dcurves::${m})
endforeach()
add_library(dcurves::dcurves ALIAS dcurves_all)
install(TARGETS dcurves_all EXPORT dcurvesTargets)
install(FILES include/dcurves/export.h include/dcurves/dcurves.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dcurves)
install(EXPORT dcurvesTargets NAMESPACE dcurves::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dcurves)
# pkg-config: the C API (dcurves/dcurves.h) and what it needs; the static
# libraries' own dependencies are private (pkg-config --static --libs).
if(BUILD_SHARED_LIBS)
  set(DCURVES_STATIC_LIBS 0)
  set(DCURVES_PC_LIBS "-ldcurves_capi")
  set(DCURVES_PC_CFLAGS "")
else()
  set(DCURVES_STATIC_LIBS 1)
  set(DCURVES_PC_LIBS "")
  foreach(m capi mesh raster format image core)
    if(TARGET dcurves_${m})
      string(APPEND DCURVES_PC_LIBS " -ldcurves_${m}")
    endif()
  endforeach()
  set(DCURVES_PC_CFLAGS "-DDCURVES_STATIC")
endif()
set(DCURVES_PC_REQUIRES_PRIVATE "pugixml spng libdeflate libjpeg zlib")
set(DCURVES_PC_LIBS_PRIVATE "-lstdc++ -lm -lpthread -ldl")
if(TARGET dcurves_mesh)
  string(APPEND DCURVES_PC_LIBS_PRIVATE " -lgmp -lmpfr")
endif()
if(TARGET dcurves_structure)
  set(DCURVES_HAVE_VISION 1)
else()
  set(DCURVES_HAVE_VISION 0)
endif()
# Relocatable: the prefix is found from the file's own folder (LIBDIR is
# lib/<multiarch> for prefix /usr on Debian: one level more than lib/).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(DCURVES_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH DCURVES_PC_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
  string(REGEX REPLACE "/$" "" DCURVES_PC_PREFIX "\${pcfiledir}/${DCURVES_PC_PREFIX}")
endif()
foreach(d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${d}}")
    set(DCURVES_PC_${d} "${CMAKE_INSTALL_${d}}")
  else()
    set(DCURVES_PC_${d} "\${prefix}/${CMAKE_INSTALL_${d}}")
  endif()
endforeach()
configure_file(cmake/dcurves.pc.in ${PROJECT_BINARY_DIR}/dcurves.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/dcurves.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/dcurvesConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dcurvesConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dcurves)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dcurvesConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dcurvesConfig.cmake ${PROJECT_BINARY_DIR}/dcurvesConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dcurves)

# The extension in Inkscape's system folder (for prefix /usr:
# /usr/share/inkscape/extensions/).
add_subdirectory(inkscape)
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
# cpack -G DEB: the Debian package (docs/PACKAGING.md).
include(cmake/Packaging.cmake)

# The browser build (web/, emscripten), before tests/ (its ctests).
include(cmake/Web.cmake)

if(DCURVES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module dcurves (after tests/: its pytest files are ctests too).
if(DCURVES_PYTHON AND TARGET dcurves_vectorize)
  add_subdirectory(python)
endif()
if(DCURVES_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(DCURVES_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
