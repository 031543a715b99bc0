# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets, one per parser (configure with clang and -DDCURVES_FUZZ=ON;
# scripts/fuzz builds and runs them). They may use format/'s private headers.
file(GLOB DCURVES_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${DCURVES_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^fuzz_mesh" AND NOT TARGET dcurves_mesh)
    continue()  # the mesh module is optional (DCURVES_WITH_MESH)
  endif()
  if(name MATCHES "^fuzz_(scene|camera_path)$" AND NOT TARGET dcurves_scene)
    continue()  # the scene module needs CGAL too
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/format)
  target_link_libraries(${name} PRIVATE dcurves::format dcurves::image pugixml::pugixml)
  if(TARGET dcurves_mesh)
    target_link_libraries(${name} PRIVATE dcurves::mesh)
  endif()
  if(TARGET dcurves_scene)
    target_link_libraries(${name} PRIVATE dcurves::scene)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
