# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::format — the document model, its readers and writers.
add_library(dcurves_format
  result.cpp
  document.cpp
  geometry.cpp
  io.cpp
  number.cpp
  xml_util.cpp
  svg_path.cpp
  svg_transform.cpp
  svg_color.cpp
  svg_reader.cpp
  svg_writer.cpp
  base64.cpp
  orzan2008.cpp
)
add_library(dcurves::format ALIAS dcurves_format)
set_target_properties(dcurves_format PROPERTIES OUTPUT_NAME dcurves_format)
target_include_directories(dcurves_format
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dcurves_format PRIVATE DCURVES_BUILDING)
if(NOT BUILD_SHARED_LIBS)
  target_compile_definitions(dcurves_format PUBLIC DCURVES_STATIC)
endif()
target_link_libraries(dcurves_format PUBLIC glm::glm PRIVATE pugixml::pugixml)
