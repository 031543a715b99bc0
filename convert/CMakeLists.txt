# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::convert — structure-preserving abstraction of photos (thesis
# ch. 2 §3.3, §4): detail removal, shape abstraction, line drawings, local
# control, by gradient reconstruction (DCT Poisson solve); temporally coherent
# video simplification (Part II ch. 1: spatiotemporal morphology along the
# optical flow, OpenCV's DIS or Farnebäck flow); exact motion fields of
# animations (Part III ch. 6 §2.1, by the raster renderer). Needs the structure
# module, and the vectorizer's chain tracing and curve fitting.
if(TARGET dcurves_structure AND TARGET dcurves_vectorize)
  dcurves_add_module(convert
    abstract.cpp
    intrinsic.cpp
    lines.cpp
    motion.cpp
    poisson.cpp
    video.cpp
    video_morph.cpp
    watercolor.cpp
    watercolor_tex.cpp
  )
  target_link_libraries(dcurves_convert
    PUBLIC dcurves::structure dcurves::raster dcurves::format dcurves::vectorize
    PRIVATE opencv_core opencv_imgproc opencv_video Eigen3::Eigen)
endif()
