# SPDX-License-Identifier: GPL-3.0-or-later
# The dcurves command-line tool, built at build/dcurves. The commands built on
# OpenCV (vectorize, sample-colors, abstract) are in the vision plugin
# (dcurves-vision.so), loaded only when one of them runs.
set(DCURVES_CLI_COMMON common.cpp progress.cpp)
add_executable(dcurves_cli main.cpp cmd_document.cpp cmd_render.cpp cmd_animate.cpp ${DCURVES_CLI_COMMON})
set_target_properties(dcurves_cli PROPERTIES OUTPUT_NAME dcurves
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(dcurves_cli PRIVATE DCURVES_VERSION="${PROJECT_VERSION}" DCURVES_HAVE_raster)
target_link_libraries(dcurves_cli PRIVATE dcurves::format dcurves::raster dcurves::image CLI11::CLI11)
if(TARGET dcurves_mesh)
  target_link_libraries(dcurves_cli PRIVATE dcurves::mesh)
  target_compile_definitions(dcurves_cli PRIVATE DCURVES_HAVE_mesh)
endif()
install(TARGETS dcurves_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TARGET dcurves_vectorize AND TARGET dcurves_convert)
  dcurves_add_plugin(vision vision_main.cpp cmd_vectorize.cpp cmd_abstract.cpp ${DCURVES_CLI_COMMON})
  target_link_libraries(dcurves_plugin_vision PRIVATE dcurves::vectorize dcurves::convert
    dcurves::structure dcurves::raster dcurves::image dcurves::format CLI11::CLI11)
  # The executable needs the plugin at run time.
  add_dependencies(dcurves_cli dcurves_plugin_vision)
endif()
foreach(p oiio videoio)
  if(TARGET dcurves_plugin_${p})
    add_dependencies(dcurves_cli dcurves_plugin_${p})
  endif()
endforeach()
