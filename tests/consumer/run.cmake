# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the build tree into a fresh prefix, then builds the README's C
# example against it from a clean folder twice: through find_package(dcurves)
# and through pkg-config; runs both on a sample. Run by CTest:
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCC=... [-DLIBDIR=lib] -P run.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

# A program that loads and renders links no heavy library: OpenImageIO,
# OpenCV and what they pull in (ffmpeg, GDAL) are behind plugins.
function(check_light exe)
  run(ldd ${exe})
  string(REGEX MATCHALL "\n" lines "\n${out}")
  list(LENGTH lines nlibs)
  message(STATUS "ldd ${exe}: ${nlibs} libraries")
  if(nlibs GREATER 20 OR out MATCHES "OpenImageIO|opencv|avcodec|gdal")
    message(FATAL_ERROR "${exe} links ${nlibs} libraries (at most 20, none heavy):\n${out}")
  endif()
endfunction()

# A sanitized build (SANITIZE, from DCURVES_SANITIZE): its libraries need the
# sanitizer runtimes linked into the consumer too. CMake reads the variables
# at the consumers' first configure; the pkg-config build adds them itself.
set(san "")
if(SANITIZE)
  set(san -fsanitize=${SANITIZE})
  foreach(v CFLAGS CXXFLAGS LDFLAGS)
    set(ENV{${v}} "${san}")
  endforeach()
endif()

if(NOT LIBDIR)
  set(LIBDIR lib)  # CMAKE_INSTALL_LIBDIR: lib/<multiarch> for prefix /usr on Debian
endif()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/src)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
foreach(f CMakeLists.txt example.c)
  file(COPY ${SOURCE_DIR}/tests/consumer/${f} DESTINATION ${WORK_DIR}/src)
endforeach()
set(sample ${SOURCE_DIR}/samples/two-sides.svg)

# 1. CMake package.
run(${CMAKE_COMMAND} -S ${WORK_DIR}/src -B ${WORK_DIR}/build -G Ninja -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/example ${sample})
message(STATUS "find_package: ${out}")
if(NOT out MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+: [0-9]+ curves, 256x[0-9]+, centre #[0-9a-f]+")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
set(first "${out}")
check_light(${WORK_DIR}/build/example)

# 2. pkg-config, compiled and linked by the C compiler.
# The default build installs static libraries: --static adds their private
# dependencies (PC_STATIC; empty in a shared build).
run(${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${WORK_DIR}/prefix/${LIBDIR}/pkgconfig
    pkg-config --cflags --libs ${PC_STATIC} dcurves)
string(STRIP "${out}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${CC} -std=c11 ${san} -c ${WORK_DIR}/src/example.c -o ${WORK_DIR}/example.o ${flags})
# Shared libraries: the program finds them through its RPATH.
if(NOT PC_STATIC)
  list(APPEND flags -Wl,-rpath,${WORK_DIR}/prefix/${LIBDIR})
endif()
run(${CC} ${san} ${WORK_DIR}/example.o -o ${WORK_DIR}/example-pc ${flags})
run(${WORK_DIR}/example-pc ${sample})
message(STATUS "pkg-config: ${out}")
if(NOT out STREQUAL first)
  message(FATAL_ERROR "the two builds differ: '${first}' vs '${out}'")
endif()

# 3. A C++ program through the CMake package: the same picture, and no heavy
#    library either.
file(COPY ${SOURCE_DIR}/tests/consumer/cpp DESTINATION ${WORK_DIR}/src)
run(${CMAKE_COMMAND} -S ${WORK_DIR}/src/cpp -B ${WORK_DIR}/build-cpp -G Ninja -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build-cpp)
run(${WORK_DIR}/build-cpp/example_cpp ${sample} ${WORK_DIR}/cpp.png)
message(STATUS "C++: ${out}")
string(REGEX REPLACE "^[0-9.]+: " "" first_tail "${first}")
if(NOT out STREQUAL first_tail OR NOT EXISTS ${WORK_DIR}/cpp.png)
  message(FATAL_ERROR "the C++ program differs: '${first_tail}' vs '${out}'")
endif()
check_light(${WORK_DIR}/build-cpp/example_cpp)

# 4. The README shows this very program.
file(READ ${SOURCE_DIR}/README.md readme)
file(READ ${SOURCE_DIR}/tests/consumer/example.c example)
string(FIND "${readme}" "```c\n${example}```" at)
if(at LESS 0)
  message(FATAL_ERROR "README.md's C example differs from tests/consumer/example.c")
endif()
