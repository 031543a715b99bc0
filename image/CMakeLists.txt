# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::image — image files: PNG (read: libspng; write: zlib, checksums on libdeflate) and JPEG (libjpeg-turbo) built
# in; every other format through OpenImageIO in the "oiio" plugin
# (dcurves-oiio.so), loaded on first use.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET GLOBAL spng)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET GLOBAL libdeflate)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)
dcurves_add_module(image
  image_io.cpp
  image_stream.cpp
  png.cpp
  jpeg.cpp
  video.cpp
  frames.cpp
)
target_link_libraries(dcurves_image
  PUBLIC dcurves::core
  PRIVATE PkgConfig::SPNG PkgConfig::LIBDEFLATE JPEG::JPEG ZLIB::ZLIB)
# Without FP-exception semantics the PNG writer's row quantizer vectorizes.
set_source_files_properties(png.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")

# The plugin: OpenImageIO is looked for only here; without it (or with
# DCURVES_WITH_OIIO=OFF) the other formats report what to install.
option(DCURVES_WITH_OIIO "Build the OpenImageIO plugin (TIFF, EXR, WebP, ... )" ON)
if(DCURVES_WITH_OIIO)
  find_package(OpenImageIO REQUIRED)
  dcurves_add_plugin(oiio oiio_plugin.cpp)
  target_include_directories(dcurves_plugin_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dcurves_plugin_oiio PRIVATE OpenImageIO::OpenImageIO)
endif()

# Video files through OpenCV's videoio, in the "videoio" plugin.
option(DCURVES_WITH_VIDEO "Build the OpenCV videoio plugin (.mp4, .avi)" ON)
if(DCURVES_WITH_VIDEO)
  dcurves_add_plugin(videoio video_plugin.cpp)
  target_link_libraries(dcurves_plugin_videoio PRIVATE opencv_core opencv_videoio)
endif()
