# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::mesh — finite-element diffusion curves on a CGAL triangle mesh
# (thesis ch. 3 §5.2). CGAL is confined to build.cpp (slow templates).
dcurves_add_module(mesh
  build.cpp
  solve.cpp
  mesh_text.cpp
  raster_mesh.cpp
  pdf.cpp
  svg_mesh.cpp
)
target_link_libraries(dcurves_mesh
  PUBLIC dcurves::format
  PRIVATE dcurves::core CGAL::CGAL Eigen3::Eigen)
