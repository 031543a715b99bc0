# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves::core — what every module shares. parallel.cpp: the thread pool
# (include/dcurves/core/parallel.h), whose idle threads sleep.
dcurves_add_module(core parallel.cpp)
target_link_libraries(dcurves_core PUBLIC Threads::Threads)
