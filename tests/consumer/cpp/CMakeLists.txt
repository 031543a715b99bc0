# SPDX-License-Identifier: GPL-3.0-or-later
# A C++ program built against an installed dcurves (tests/consumer/run.cmake):
# loads a document, renders it and writes a PNG through the C++ modules.
cmake_minimum_required(VERSION 3.16)
project(dcurves_cpp_consumer LANGUAGES CXX)
find_package(dcurves 0.1 REQUIRED)
add_executable(example_cpp example.cpp)
# C++20 comes from the package (dcurves::core requires it).
target_link_libraries(example_cpp PRIVATE dcurves::format dcurves::raster dcurves::image)
