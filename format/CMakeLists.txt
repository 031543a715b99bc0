# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::format — the document model, its readers and writers.
dcurves_add_module(format
  document.cpp
  geometry.cpp
  io.cpp
  memory.cpp
  number.cpp
  xml_util.cpp
  svg_path.cpp
  svg_transform.cpp
  svg_color.cpp
  svg_values.cpp
  svg_reader.cpp
  svg_writer.cpp
  svg_preview.cpp
  animation.cpp
  base64.cpp
  orzan2008.cpp
  strokes.cpp
  witness.cpp
)
if(NOT TARGET ZLIB::ZLIB)  # the web build (web/) brings its own
  find_package(ZLIB REQUIRED)
endif()
target_link_libraries(dcurves_format PUBLIC dcurves::core glm::glm PRIVATE pugixml::pugixml ZLIB::ZLIB)
