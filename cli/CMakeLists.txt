# SPDX-License-Identifier: GPL-3.0-or-later
# The dcurves command-line tool, built at build/dcurves. The commands built on
# OpenCV (vectorize, sample-colors, abstract, simplify-video, watercolor,
# stylize-3d) and on the convert module (intrinsic, relight) are in the vision plugin
# (dcurves-vision.so), loaded only when one of them runs.
# Each source is compiled once: object libraries shared by the executable,
# the plugin, the manual generator (dcurves_docgen) and test_progress.
add_library(dcurves_cli_common OBJECT common.cpp files.cpp color_option.cpp progress.cpp)
target_link_libraries(dcurves_cli_common PUBLIC dcurves::format dcurves::raster dcurves::image CLI11::CLI11)
add_library(dcurves_cli_commands OBJECT cmd_document.cpp cmd_render.cpp render_stream.cpp cmd_animate.cpp)
target_compile_definitions(dcurves_cli_commands PRIVATE DCURVES_HAVE_raster)
target_link_libraries(dcurves_cli_commands PUBLIC dcurves_cli_common)
if(TARGET dcurves_mesh)
  target_link_libraries(dcurves_cli_commands PUBLIC dcurves::mesh)
  target_compile_definitions(dcurves_cli_commands PRIVATE DCURVES_HAVE_mesh)
endif()
add_executable(dcurves_cli main.cpp)
set_target_properties(dcurves_cli PROPERTIES OUTPUT_NAME dcurves
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(dcurves_cli PRIVATE DCURVES_VERSION="${PROJECT_VERSION}" DCURVES_HAVE_raster)
target_link_libraries(dcurves_cli PRIVATE dcurves_cli_commands dcurves_cli_common)
if(TARGET dcurves_mesh)
  target_compile_definitions(dcurves_cli PRIVATE DCURVES_HAVE_mesh)
endif()
install(TARGETS dcurves_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TARGET dcurves_vectorize AND TARGET dcurves_convert)
  add_library(dcurves_cli_vision OBJECT cmd_vectorize.cpp cmd_abstract.cpp cmd_simplify_video.cpp
    cmd_watercolor.cpp cmd_intrinsic.cpp)
  target_link_libraries(dcurves_cli_vision PUBLIC dcurves_cli_common dcurves::vectorize dcurves::convert
    dcurves::structure opencv_core)
  if(TARGET dcurves_scene)
    target_sources(dcurves_cli_vision PRIVATE cmd_stylize3d.cpp)
    target_link_libraries(dcurves_cli_vision PUBLIC dcurves::scene)
  endif()
  dcurves_add_plugin(vision vision_main.cpp)
  if(TARGET dcurves_scene)
    target_compile_definitions(dcurves_plugin_vision PRIVATE DCURVES_HAVE_scene)
  endif()
  target_link_libraries(dcurves_plugin_vision PRIVATE dcurves_cli_vision dcurves_cli_common)
  # The executable needs the plugin at run time.
  add_dependencies(dcurves_cli dcurves_plugin_vision)
endif()
foreach(p oiio videoio)
  if(TARGET dcurves_plugin_${p})
    add_dependencies(dcurves_cli dcurves_plugin_${p})
  endif()
endforeach()

# dcurves_docgen (cli/docgen.cpp, not installed) writes the man pages and the
# bash, zsh and fish completions from the same add_* definitions as the
# executable and the plugin, at build time, into build/share/ (the install
# layout); `cmake --install` copies them (component "doc").
set(DCURVES_MANUAL_DATE "2026-12-17")  # the manual's date: set with the version
add_executable(dcurves_docgen docgen.cpp)
target_compile_definitions(dcurves_docgen PRIVATE DCURVES_VERSION="${PROJECT_VERSION}" DCURVES_HAVE_raster)
set_source_files_properties(docgen.cpp PROPERTIES COMPILE_DEFINITIONS
  "DCURVES_MANUAL_DATE=\"${DCURVES_MANUAL_DATE}\";DCURVES_DESCRIPTION=\"${PROJECT_DESCRIPTION}\"")
target_link_libraries(dcurves_docgen PRIVATE dcurves_cli_commands dcurves_cli_common)
if(TARGET dcurves_mesh)
  target_compile_definitions(dcurves_docgen PRIVATE DCURVES_HAVE_mesh)
endif()
if(TARGET dcurves_cli_vision)
  target_link_libraries(dcurves_docgen PRIVATE dcurves_cli_vision)
  if(TARGET dcurves_scene)
    set_property(SOURCE docgen.cpp APPEND PROPERTY COMPILE_DEFINITIONS DCURVES_HAVE_scene)
  endif()
  set_property(SOURCE docgen.cpp APPEND PROPERTY COMPILE_DEFINITIONS DCURVES_DOCGEN_VISION)
endif()
set(DCURVES_DOCS_DIR ${PROJECT_BINARY_DIR}/share)
set(DCURVES_COMPLETIONS
  ${DCURVES_DOCS_DIR}/bash-completion/completions/dcurves
  ${DCURVES_DOCS_DIR}/zsh/site-functions/_dcurves
  ${DCURVES_DOCS_DIR}/fish/vendor_completions.d/dcurves.fish)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/docs.stamp
  COMMAND dcurves_docgen ${DCURVES_DOCS_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/docs.stamp
  BYPRODUCTS ${DCURVES_COMPLETIONS}
  DEPENDS dcurves_docgen
  COMMENT "Generating the man pages and shell completions"
  VERBATIM)
add_custom_target(dcurves_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/docs.stamp)
install(DIRECTORY ${DCURVES_DOCS_DIR}/man/man1/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT doc
  FILES_MATCHING PATTERN "dcurves*.1")
install(FILES ${DCURVES_DOCS_DIR}/bash-completion/completions/dcurves
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT doc)
install(FILES ${DCURVES_DOCS_DIR}/zsh/site-functions/_dcurves
  DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions COMPONENT doc)
install(FILES ${DCURVES_DOCS_DIR}/fish/vendor_completions.d/dcurves.fish
  DESTINATION ${CMAKE_INSTALL_DATADIR}/fish/vendor_completions.d COMPONENT doc)
