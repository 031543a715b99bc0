# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::structure — scale-space structure extraction (thesis ch. 2 §3.1):
# multi-scale Canny on the Di Zenzo colour gradient, edge lifetime and best
# scale. Parallel loops use cv::parallel_for_ (OpenCV's TBB backend), so the
# filters and our own loops share one thread pool.
dcurves_add_module(structure
  scale_space.cpp
  structure.cpp
)
set_source_files_properties(scale_space.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
target_link_libraries(dcurves_structure
  PUBLIC dcurves::core dcurves::format
  PRIVATE opencv_core opencv_imgproc)
