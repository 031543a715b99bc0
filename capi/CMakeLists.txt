# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::capi — the C API (include/dcurves/dcurves.h) for embedding.
dcurves_add_module(capi capi.cpp)
target_link_libraries(dcurves_capi PUBLIC dcurves::format PRIVATE dcurves::raster dcurves::vectorize)
if(TARGET dcurves_mesh)
  target_link_libraries(dcurves_capi PRIVATE dcurves::mesh)
  target_compile_definitions(dcurves_capi PRIVATE DCURVES_HAVE_mesh)
endif()
target_compile_definitions(dcurves_capi PRIVATE DCURVES_VERSION="${PROJECT_VERSION}"
  DCURVES_VERSION_NUMBER_BUILD=${PROJECT_VERSION_MAJOR}*10000+${PROJECT_VERSION_MINOR}*100+${PROJECT_VERSION_PATCH})
