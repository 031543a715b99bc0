# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::raster — the diffusion-curve raster renderer (thesis ch. 3 §2.2).
dcurves_add_module(raster
  constraints.cpp
  multigrid.cpp
  multigrid_avx2.cpp
  direct.cpp
  blur.cpp
  blur_avx2.cpp
  render.cpp
  colorfit.cpp
)
# The hot loops (smoothing, restriction, blur) are written for the
# vectorizer; -O3 and finite math let GCC vectorize the max reductions.
set_source_files_properties(constraints.cpp PROPERTIES COMPILE_OPTIONS "-O3")
set_source_files_properties(multigrid.cpp multigrid_avx2.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-ffinite-math-only;-fno-signed-zeros")
# The blur takes NaN sigmas (as 0), so its compares must see them: no
# -ffinite-math-only there. Its 8-float vectors pass between internal
# inline functions only: the ABI note GCC gives for them without AVX does
# not apply.
set_source_files_properties(blur.cpp blur_avx2.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-math-errno;-fno-trapping-math;-fno-signed-zeros;$<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>")
target_link_libraries(dcurves_raster
  PUBLIC dcurves::format
  PRIVATE dcurves::core $<BUILD_INTERFACE:Eigen3::Eigen>)
# Threads come from dcurves::core; `#pragma omp simd` (vector reductions in
# the inner loops) needs no OpenMP runtime.
target_compile_options(dcurves_raster PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd>)
