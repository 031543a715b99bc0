# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::scene — 3D scenes for the dynamic solid textures (thesis Part III
# ch. 5): meshes (read with CGAL, confined to mesh_io.cpp), cameras and camera
# paths, a multi-threaded CPU rasterizer to a G-buffer (GLM), solid textures
# with the object-space infinite zoom, and the styles (watercolor, binary,
# collage; the watercolor compositing and paper grain of dcurves::convert).
find_package(CGAL REQUIRED)
dcurves_add_module(scene
  scene.cpp
  primitives.cpp
  gbuffer.cpp
  mesh_io.cpp
  camera_path.cpp
  scene_file.cpp
  solid.cpp
  stylize.cpp
  stylize_avx2.cpp
)
target_link_libraries(dcurves_scene
  PUBLIC dcurves::core glm::glm
  PRIVATE dcurves::convert dcurves::image $<BUILD_INTERFACE:CGAL::CGAL>)
if(NOT BUILD_SHARED_LIBS)
  target_link_libraries(dcurves_scene INTERFACE $<INSTALL_INTERFACE:gmp> $<INSTALL_INTERFACE:mpfr>)
endif()
# The AVX2 build's 8-float vectors pass between internal inline functions
# only: the ABI note GCC gives for them does not apply (as raster/blur).
set_source_files_properties(stylize_avx2.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>")
