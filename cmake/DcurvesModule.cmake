# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves_add_module(NAME SOURCES...): the library target dcurves_NAME with its
# alias dcurves::NAME. Public headers live in include/dcurves/NAME/, private
# ones next to the sources; symbols are hidden unless marked DCURVES_API
# (DCURVES_BUILDING while compiling the library, DCURVES_STATIC for users of a
# static build).
function(dcurves_add_module name)
  add_library(dcurves_${name} ${ARGN})
  add_library(dcurves::${name} ALIAS dcurves_${name})
  set_target_properties(dcurves_${name} PROPERTIES OUTPUT_NAME dcurves_${name})
  target_include_directories(dcurves_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dcurves_${name} PRIVATE DCURVES_BUILDING)
  if(NOT BUILD_SHARED_LIBS)
    target_compile_definitions(dcurves_${name} PUBLIC DCURVES_STATIC)
  endif()
  # Installed as dcurves::NAME (cmake/dcurvesConfig.cmake.in).
  set_target_properties(dcurves_${name} PROPERTIES EXPORT_NAME ${name})
  if(BUILD_SHARED_LIBS)
    # libdcurves_NAME.so.0.1 (SONAME): the ABI is the minor version's, as in
    # dcurvesConfigVersion.cmake (SameMinorVersion).
    set_target_properties(dcurves_${name} PROPERTIES INSTALL_RPATH "$ORIGIN"
      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  endif()
  install(TARGETS dcurves_${name} EXPORT dcurvesTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/dcurves/${name})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/dcurves/${name}
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dcurves)
  endif()
  set_property(GLOBAL APPEND PROPERTY DCURVES_MODULES ${name})
endfunction()

# dcurves_add_plugin(NAME SOURCES...): the loadable module dcurves-NAME.so
# (include/dcurves/core/plugin.h), built into build/plugins/ and installed in
# lib/dcurves/. Only its entry points (extern "C", default visibility) are
# exported.
function(dcurves_add_plugin name)
  add_library(dcurves_plugin_${name} MODULE ${ARGN})
  set_target_properties(dcurves_plugin_${name} PROPERTIES
    PREFIX "" OUTPUT_NAME dcurves-${name}
    LIBRARY_OUTPUT_DIRECTORY ${DCURVES_PLUGIN_DIR})
  if(BUILD_SHARED_LIBS)
    # Installed in LIBDIR/dcurves/; the shared libraries are one level up.
    set_target_properties(dcurves_plugin_${name} PROPERTIES INSTALL_RPATH "$ORIGIN/..")
  endif()
  target_link_libraries(dcurves_plugin_${name} PRIVATE dcurves::core)
  target_link_options(dcurves_plugin_${name} PRIVATE -Wl,--no-undefined)
  install(TARGETS dcurves_plugin_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/dcurves)
  set_property(GLOBAL APPEND PROPERTY DCURVES_PLUGINS dcurves_plugin_${name})
endfunction()
