# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark programs (figures in docs/PERFORMANCE.md; scripts/bench).
if(TARGET dcurves_raster)
  add_executable(bench_raster bench_raster.cpp)
  target_compile_definitions(bench_raster PRIVATE DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_raster PRIVATE dcurves::raster dcurves::image dcurves::format benchmark::benchmark
    dcurves::core)
endif()
if(TARGET dcurves_image AND TARGET dcurves_raster)
  add_executable(bench_image bench_image.cpp)
  target_compile_definitions(bench_image PRIVATE DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_image PRIVATE dcurves::image dcurves::raster dcurves::format
    benchmark::benchmark PkgConfig::SPNG)
endif()
if(TARGET dcurves_mesh AND TARGET dcurves_raster)
  add_executable(bench_mesh bench_mesh.cpp)
  target_compile_definitions(bench_mesh PRIVATE DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_mesh PRIVATE dcurves::mesh dcurves::raster dcurves::image dcurves::format benchmark::benchmark)
endif()
if(TARGET dcurves_structure)
  add_executable(bench_structure bench_structure.cpp)
  target_compile_definitions(bench_structure PRIVATE DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_structure PRIVATE dcurves::structure dcurves::raster dcurves::image dcurves::format
    benchmark::benchmark opencv_core opencv_imgproc)
endif()
if(TARGET dcurves_vectorize AND TARGET dcurves_structure)
  # Not a Google Benchmark: quality (PSNR) and speed over photos, scripts/quality.
  add_executable(quality_vectorize quality_vectorize.cpp)
  target_link_libraries(quality_vectorize PRIVATE dcurves::vectorize dcurves::raster dcurves::image dcurves::format
    opencv_core opencv_imgproc)
endif()
if(TARGET dcurves_convert)
  # Not a Google Benchmark: the video simplification's measures, scripts/quality.
  add_executable(bench_video bench_video.cpp)
  target_include_directories(bench_video PRIVATE ${PROJECT_SOURCE_DIR}/convert)
  target_link_libraries(bench_video PRIVATE dcurves::convert dcurves::image benchmark::benchmark opencv_core
    opencv_imgproc)
  add_executable(quality_video quality_video.cpp)
  target_include_directories(quality_video PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(quality_video PRIVATE dcurves::convert opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
  add_executable(quality_watercolor quality_watercolor.cpp)
  target_include_directories(quality_watercolor PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(quality_watercolor PRIVATE DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(quality_watercolor PRIVATE dcurves::convert opencv_core opencv_imgproc opencv_imgcodecs
    opencv_videoio)
  add_executable(bench_watercolor bench_watercolor.cpp)
  target_include_directories(bench_watercolor PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(bench_watercolor PRIVATE dcurves::convert benchmark::benchmark)
  add_executable(bench_abstract bench_abstract.cpp)
  target_link_libraries(bench_abstract PRIVATE dcurves::convert dcurves::structure dcurves::raster
    dcurves::image dcurves::format benchmark::benchmark opencv_core opencv_imgproc)
endif()
if(TARGET dcurves_raster)
  # Not a Google Benchmark: the stopping rule's study (docs/PERFORMANCE.md).
  add_executable(study_stopping study_stopping.cpp)
  target_compile_definitions(study_stopping PRIVATE DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(study_stopping PRIVATE ${PROJECT_SOURCE_DIR}/raster)
  target_link_libraries(study_stopping PRIVATE dcurves::raster dcurves::image dcurves::format dcurves::core)
endif()
if(TARGET dcurves_raster)
  # Not a Google Benchmark: warm against cold starts (docs/PERFORMANCE.md).
  add_executable(study_warm study_warm.cpp)
  target_link_libraries(study_warm PRIVATE dcurves::raster dcurves::format)
  add_executable(study_warm_local study_warm_local.cpp)
  target_include_directories(study_warm_local PRIVATE ${PROJECT_SOURCE_DIR}/raster)
  target_link_libraries(study_warm_local PRIVATE dcurves::raster dcurves::format dcurves::core)
endif()
if(TARGET dcurves_scene)
  # The dynamic solid textures: speed (Google Benchmark) and measures (scripts/quality-stylize3d).
  add_executable(bench_stylize3d bench_stylize3d.cpp)
  target_link_libraries(bench_stylize3d PRIVATE dcurves::scene benchmark::benchmark)
  add_executable(quality_stylize3d quality_stylize3d.cpp)
  target_include_directories(quality_stylize3d PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(quality_stylize3d PRIVATE dcurves::scene dcurves::image dcurves::convert)
endif()
if(TARGET dcurves_scene AND TARGET dcurves_convert)
  # Intrinsic images: the ground truth (scripts/quality-intrinsic) and the
  # speed benchmark.
  include(intrinsic_truth.cmake)
  add_executable(quality_intrinsic quality_intrinsic.cpp)
  target_link_libraries(quality_intrinsic PRIVATE dcurves_intrinsic_truth dcurves::image)
  add_executable(bench_intrinsic bench_intrinsic.cpp)
  target_link_libraries(bench_intrinsic PRIVATE dcurves_intrinsic_truth benchmark::benchmark)
endif()
