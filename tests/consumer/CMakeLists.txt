# SPDX-License-Identifier: GPL-3.0-or-later
# A program built against an installed dcurves (tests/consumer/run.cmake):
# the README's C example, linked through the CMake package.
cmake_minimum_required(VERSION 3.16)
# A C-only project: the package must not need a C++ language or OpenMP here.
project(dcurves_consumer LANGUAGES C)
find_package(dcurves 0.1 REQUIRED)
add_executable(example example.c)
target_link_libraries(example PRIVATE dcurves::capi)
