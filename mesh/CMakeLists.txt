# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::mesh — finite-element diffusion curves on a CGAL triangle mesh
# (thesis ch. 3 §5.2). CGAL is confined to build.cpp (slow templates).
find_package(CGAL REQUIRED)
dcurves_add_module(mesh
  build.cpp
  solve.cpp
  mesh_text.cpp
  raster_mesh.cpp
  pdf.cpp
  svg_mesh.cpp
)
# The mesh outputs use the raster blur (include/dcurves/mesh/outputs.h
# includes render.h) and zlib (PDF streams).
find_package(ZLIB REQUIRED)
target_link_libraries(dcurves_mesh
  PUBLIC dcurves::format dcurves::raster
  PRIVATE dcurves::core $<BUILD_INTERFACE:CGAL::CGAL> $<BUILD_INTERFACE:Eigen3::Eigen> ZLIB::ZLIB)
# CGAL and Eigen are header-only here; what CGAL links (GMP, MPFR) is what an
# installed static libdcurves_mesh needs.
if(NOT BUILD_SHARED_LIBS)
  target_link_libraries(dcurves_mesh INTERFACE $<INSTALL_INTERFACE:gmp> $<INSTALL_INTERFACE:mpfr>)
endif()
