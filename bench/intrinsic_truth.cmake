# SPDX-License-Identifier: GPL-3.0-or-later
# Intrinsic images (thesis ch. 7 §5): the ground-truth scene, scripted strokes,
# measures and baselines (bench/intrinsic_truth.h). One static library, compiled
# once, for its unit test (tests/) and for the quality and speed programs
# (bench/); included from both folders, defined by the first.
if(NOT TARGET dcurves_intrinsic_truth AND TARGET dcurves_scene AND TARGET dcurves_convert)
  add_library(dcurves_intrinsic_truth STATIC ${CMAKE_CURRENT_LIST_DIR}/intrinsic_truth.cpp)
  target_include_directories(dcurves_intrinsic_truth PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(dcurves_intrinsic_truth PUBLIC dcurves::scene dcurves::convert dcurves::format)
endif()
