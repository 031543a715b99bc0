# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::raster — the diffusion-curve raster renderer (thesis ch. 3 §2.2).
find_package(OpenMP REQUIRED COMPONENTS CXX)
dcurves_add_module(raster
  constraints.cpp
  multigrid.cpp
  direct.cpp
  blur.cpp
  render.cpp
  colorfit.cpp
)
# The hot loops (smoothing, restriction, blur) are written for the
# vectorizer; -O3 and finite math let GCC vectorize the max reductions.
set_source_files_properties(constraints.cpp PROPERTIES COMPILE_OPTIONS "-O3")
set_source_files_properties(multigrid.cpp blur.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-ffinite-math-only;-fno-signed-zeros")
target_link_libraries(dcurves_raster
  PUBLIC dcurves::format
  PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:OpenMP::OpenMP_CXX>)
if(NOT BUILD_SHARED_LIBS)
  target_link_libraries(dcurves_raster INTERFACE $<INSTALL_INTERFACE:gomp>)
endif()
