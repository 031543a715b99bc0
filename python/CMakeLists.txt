# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module dcurves (docs/PYTHON.md): the compiled extension
# dcurves._dcurves (dcurves_module.cpp, pybind11) and the pure-Python
# package dcurves/ (re-exports, exceptions, type stubs). The build tree holds
# an importable package in build/python/ (PYTHONPATH=build/python);
# `cmake --install` puts it into the interpreter's site-packages under the
# install prefix (DCURVES_PYTHON_INSTALL_DIR).
set(DCURVES_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/dcurves)

# NO_EXTRAS: no LTO or strip (the libraries are built without LTO; ccache).
pybind11_add_module(dcurves_python MODULE NO_EXTRAS dcurves_module.cpp)
set_target_properties(dcurves_python PROPERTIES
  OUTPUT_NAME _dcurves
  LIBRARY_OUTPUT_DIRECTORY ${DCURVES_PYTHON_PACKAGE_DIR})
target_compile_definitions(dcurves_python PRIVATE DCURVES_VERSION="${PROJECT_VERSION}")
# codecs.h (private, inline): read_image()'s pixel rule for array input.
target_include_directories(dcurves_python PRIVATE ${PROJECT_SOURCE_DIR}/image)
target_link_libraries(dcurves_python PRIVATE dcurves::vectorize dcurves::raster dcurves::image
  dcurves::format dcurves::core)
if(TARGET dcurves_mesh)
  target_link_libraries(dcurves_python PRIVATE dcurves::mesh)
  target_compile_definitions(dcurves_python PRIVATE DCURVES_HAVE_mesh)
endif()
# The image plugins (TIFF, EXR ...) are found at run time like the CLI's.
get_property(_dcurves_plugins GLOBAL PROPERTY DCURVES_PLUGINS)
if(_dcurves_plugins)
  add_dependencies(dcurves_python ${_dcurves_plugins})
endif()

# The pure-Python files, copied beside the extension at build time.
set(DCURVES_PYTHON_FILES __init__.py _errors.py __init__.pyi py.typed dask.py)
set(_copied "")
foreach(f ${DCURVES_PYTHON_FILES})
  add_custom_command(OUTPUT ${DCURVES_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/dcurves/${f} ${DCURVES_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dcurves/${f}
    VERBATIM)
  list(APPEND _copied ${DCURVES_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(dcurves_python_files ALL DEPENDS ${_copied})
add_dependencies(dcurves_python dcurves_python_files)

# Install: site-packages of the interpreter for the install prefix, relative
# to it (so `cmake --install --prefix P` puts it under P): Debian's
# lib/python3/dist-packages for /usr, lib/pythonX.Y/dist-packages (Debian)
# or lib/pythonX.Y/site-packages elsewhere.
if(NOT DEFINED DCURVES_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c [=[
import os, sys, sysconfig
prefix = sys.argv[1]
debian = "deb_system" in sysconfig.get_scheme_names()
if debian and prefix == "/usr":
    print("lib/python3/dist-packages")
else:
    p = sysconfig.get_path("platlib", "posix_prefix", vars={"base": "/P", "platbase": "/P"})
    p = os.path.relpath(p, "/P")
    print(p.replace("site-packages", "dist-packages") if debian else p)
]=] ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR _site STREQUAL "")
    message(FATAL_ERROR "cannot ask ${Python_EXECUTABLE} for its site-packages folder")
  endif()
  set(DCURVES_PYTHON_INSTALL_DIR ${_site} CACHE STRING
    "Where cmake --install puts the Python package dcurves (relative to the install prefix, or absolute)")
endif()
message(STATUS "dcurves: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), installed in "
  "${DCURVES_PYTHON_INSTALL_DIR}")
if(BUILD_SHARED_LIBS)
  # Installed: the libraries from the package folder, relative to it.
  if(IS_ABSOLUTE ${DCURVES_PYTHON_INSTALL_DIR})
    set(_pkg ${DCURVES_PYTHON_INSTALL_DIR}/dcurves)
  else()
    set(_pkg ${CMAKE_INSTALL_PREFIX}/${DCURVES_PYTHON_INSTALL_DIR}/dcurves)
  endif()
  file(RELATIVE_PATH _rel ${_pkg} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(dcurves_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_rel}")
endif()
install(TARGETS dcurves_python LIBRARY DESTINATION ${DCURVES_PYTHON_INSTALL_DIR}/dcurves COMPONENT python)
list(TRANSFORM DCURVES_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/dcurves/ OUTPUT_VARIABLE _sources)
install(FILES ${_sources} DESTINATION ${DCURVES_PYTHON_INSTALL_DIR}/dcurves COMPONENT python)

# Tests: one ctest per pytest file, on the same interpreter, against the
# build tree's package and CLI.
if(DCURVES_BUILD_TESTS)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${_tests})
    get_filename_component(name ${t} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME Python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(Python.${name} PROPERTIES LABELS python ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DCURVES_CLI=$<TARGET_FILE:dcurves_cli>;DCURVES_SOURCE_DIR=${PROJECT_SOURCE_DIR};DCURVES_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};DCURVES_PYTHON_INSTALL_DIR=${DCURVES_PYTHON_INSTALL_DIR};DCURVES_SHARED=$<BOOL:${BUILD_SHARED_LIBS}>")
  endforeach()
endif()
