# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::core — what every module shares: Result/Error, Vec2, Image, atomic
# files, the plugin loader and the thread pool (parallel.cpp,
# include/dcurves/core/parallel.h, whose idle threads sleep).
dcurves_add_module(core
  result.cpp
  file.cpp
  plugin.cpp
  parallel.cpp
  big_alloc.cpp
  charconv.cpp
  isa.cpp
)
target_link_libraries(dcurves_core PUBLIC glm::glm Threads::Threads PRIVATE ${CMAKE_DL_LIBS})
target_compile_features(dcurves_core PUBLIC cxx_std_20)
# Plugins (dcurves-NAME.so) live in lib/dcurves/ when installed and in
# build/plugins/ in the build tree.
set(DCURVES_PLUGIN_DIR ${PROJECT_BINARY_DIR}/plugins CACHE INTERNAL "")
target_compile_definitions(dcurves_core PRIVATE
  DCURVES_VERSION="${PROJECT_VERSION}"
  DCURVES_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/dcurves"
  DCURVES_PLUGIN_BUILD_DIR="${DCURVES_PLUGIN_DIR}"
  DCURVES_MULTIARCH="${CMAKE_LIBRARY_ARCHITECTURE}")
