# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets, one per parser (configure with clang and -DDCURVES_FUZZ=ON;
# scripts/fuzz builds and runs them). They may use format/'s private headers.
file(GLOB DCURVES_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${DCURVES_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/format)
  target_link_libraries(${name} PRIVATE dcurves::format pugixml::pugixml)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
