# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::vectorize — photos to diffusion curves (thesis ch. 3 §3.3):
# pixel chains from the scale-space structure, Potrace-style fitting (fit*.cpp),
# colour and blur attributes.
file(GLOB DCURVES_VECTORIZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DCURVES_VECTORIZE_SOURCES)
  dcurves_add_module(vectorize ${DCURVES_VECTORIZE_SOURCES})
  target_link_libraries(dcurves_vectorize PUBLIC dcurves::format dcurves::raster)
  if(TARGET dcurves_structure)
    target_link_libraries(dcurves_vectorize PUBLIC dcurves::structure)
  endif()
  target_link_libraries(dcurves_vectorize PRIVATE dcurves::core
    opencv_core opencv_imgproc $<BUILD_INTERFACE:Eigen3::Eigen>)
endif()
