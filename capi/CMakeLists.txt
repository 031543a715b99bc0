# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::capi — the C API (include/dcurves/dcurves.h) for embedding.
dcurves_add_module(capi capi.cpp)
# The vectorizer is reached through the vision plugin (no OpenCV here);
# its header only is needed.
target_link_libraries(dcurves_capi PUBLIC dcurves::format PRIVATE dcurves::raster dcurves::image)
target_include_directories(dcurves_capi PRIVATE ${PROJECT_SOURCE_DIR}/include)
if(TARGET dcurves_mesh)
  target_link_libraries(dcurves_capi PRIVATE dcurves::mesh)
  target_compile_definitions(dcurves_capi PRIVATE DCURVES_HAVE_mesh)
endif()
target_compile_definitions(dcurves_capi PRIVATE DCURVES_VERSION="${PROJECT_VERSION}"
  DCURVES_VERSION_NUMBER_BUILD=${PROJECT_VERSION_MAJOR}*10000+${PROJECT_VERSION_MINOR}*100+${PROJECT_VERSION_PATCH})
