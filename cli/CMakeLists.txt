# SPDX-License-Identifier: GPL-3.0-or-later
# The dcurves command-line tool, built at build/dcurves.
add_executable(dcurves_cli main.cpp cmd_document.cpp cmd_animate.cpp)
set_target_properties(dcurves_cli PROPERTIES OUTPUT_NAME dcurves
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(dcurves_cli PRIVATE DCURVES_VERSION="${PROJECT_VERSION}")
target_link_libraries(dcurves_cli PRIVATE dcurves::format CLI11::CLI11)
if(TARGET dcurves_mesh AND TARGET dcurves_raster)
  # The mesh outputs (mesh/raster_mesh.cpp, pdf.cpp) use the raster blur
  # (include/dcurves/mesh/outputs.h includes render.h) and zlib.
  find_package(ZLIB REQUIRED)
  target_link_libraries(dcurves_mesh PUBLIC dcurves::raster PRIVATE ZLIB::ZLIB)
endif()
foreach(lib raster structure vectorize convert mesh)
  if(TARGET dcurves_${lib})
    target_link_libraries(dcurves_cli PRIVATE dcurves::${lib})
    target_compile_definitions(dcurves_cli PRIVATE DCURVES_HAVE_${lib})
  endif()
endforeach()
if(TARGET dcurves_vectorize AND TARGET dcurves_structure)
  target_sources(dcurves_cli PRIVATE cmd_vectorize.cpp)
  target_compile_definitions(dcurves_cli PRIVATE DCURVES_CLI_VECTORIZE)
endif()
if(TARGET dcurves_convert)
  target_sources(dcurves_cli PRIVATE cmd_abstract.cpp)
endif()
if(TARGET dcurves_raster)
  target_sources(dcurves_cli PRIVATE cmd_render.cpp)
  # animate writes video through OpenCV's VideoWriter.
  target_link_libraries(dcurves_cli PRIVATE opencv_core opencv_videoio)
endif()
install(TARGETS dcurves_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
