# SPDX-License-Identifier: GPL-3.0-or-later
# One GoogleTest executable per tests/test_*.cpp, so each can be built alone
# (cmake --build build --target test_svg_path). Shared helpers: testing.h.
include(GoogleTest)

# OpenImageIO: the tests' independent image reader (a second implementation
# beside our own codecs).
find_package(OpenImageIO REQUIRED)
add_library(dcurves_testing STATIC testing.cpp)
target_include_directories(dcurves_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dcurves_testing PUBLIC
  DCURVES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DCURVES_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(dcurves_testing PUBLIC dcurves::format GTest::gtest OpenImageIO::OpenImageIO Threads::Threads)

set(DCURVES_TEST_LIBS dcurves::format)
foreach(lib core image raster structure vectorize convert mesh scene)
  if(TARGET dcurves_${lib})
    list(APPEND DCURVES_TEST_LIBS dcurves::${lib})
  endif()
endforeach()

set(DCURVES_SLOW_TESTS test_viewers test_inkscape_ext test_tiles_peer)
file(GLOB DCURVES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${DCURVES_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_mesh" AND NOT TARGET dcurves_mesh)
    continue()  # the mesh module is optional (DCURVES_WITH_MESH)
  endif()
  if(name MATCHES "^test_(scene|gbuffer|solid|stylize|intrinsic_truth)" AND NOT TARGET dcurves_scene)
    continue()  # the scene module needs CGAL too
  endif()
  if(name MATCHES "^test_intrinsic" AND NOT TARGET dcurves_convert)
    continue()  # intrinsic images are in the convert module
  endif()
  add_executable(${name} ${src})
  # Tests may include private headers of the modules they test.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/format ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/image
    ${PROJECT_SOURCE_DIR}/structure ${PROJECT_SOURCE_DIR}/vectorize ${PROJECT_SOURCE_DIR}/convert
    ${PROJECT_SOURCE_DIR}/scene)
  target_link_libraries(${name} PRIVATE dcurves_testing ${DCURVES_TEST_LIBS} GTest::gtest_main
    pugixml::pugixml Eigen3::Eigen Threads::Threads)
  # Tests that drive external programs (Inkscape, rsvg-convert) or big direct
  # solves are labelled "slow": CI's sanitizer pass skips them (-LE slow).
  set(labels unit)
  if(name IN_LIST DCURVES_SLOW_TESTS)
    set(labels slow)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "DCURVES_CLI=$<TARGET_FILE:dcurves_cli>" LABELS ${labels})
  add_dependencies(${name} dcurves_cli)
  get_property(_plugins GLOBAL PROPERTY DCURVES_PLUGINS)
  if(_plugins)
    add_dependencies(${name} ${_plugins})
  endif()
endforeach()


# Tests that call OpenCV themselves link it (in a shared build it does not
# come through the dcurves libraries).
foreach(t test_vectorize test_structure test_abstract test_vectorize_parts test_video_simplify)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE opencv_core opencv_imgproc)
  endif()
endforeach()
# The progress display's formatter (the CLI's common objects); the pseudo-
# terminal test needs forkpty() (libutil).
if(TARGET test_progress)
  target_include_directories(test_progress PRIVATE ${PROJECT_SOURCE_DIR}/cli)
  target_link_libraries(test_progress PRIVATE dcurves_cli_common CLI11::CLI11 util)
endif()
# The intrinsic-image ground truth (bench/intrinsic_truth.cpp), a library
# shared with bench/ (which may be off).
if(TARGET test_intrinsic_truth)
  include(${PROJECT_SOURCE_DIR}/bench/intrinsic_truth.cmake)
  target_link_libraries(test_intrinsic_truth PRIVATE dcurves_intrinsic_truth)
endif()
# The animate CLI test reads its videos back with OpenCV; the frames test
# compares its video reader with OpenCV's.
foreach(t test_animate_cli test_frames)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE opencv_core opencv_videoio)
  endif()
endforeach()

# The C API exercised from C (not C++): tests/c/test_capi.c.
if(TARGET dcurves_capi)
  add_executable(test_capi_c c/test_capi.c)
  set_target_properties(test_capi_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
    LINKER_LANGUAGE CXX)  # the static dcurves libraries are C++
  target_link_libraries(test_capi_c PRIVATE dcurves::capi m)
  add_test(NAME CApi.AllFunctions COMMAND test_capi_c ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(CApi.AllFunctions PROPERTIES LABELS unit)

  # The growable structs and the error location: one case per behaviour.
  add_executable(test_capi_abi c/test_capi_abi.c)
  set_target_properties(test_capi_abi PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON LINKER_LANGUAGE CXX)
  target_link_libraries(test_capi_abi PRIVATE dcurves::capi)
  foreach(case StructTooSmall:struct-too-small StructTooLarge:struct-too-large
      FutureStructAccepted:future-struct-accepted UnknownFieldRefused:unknown-field-refused
      InitMacrosMatch:init-macros-match ErrorLocationParse:error-location-parse
      ErrorLocationCleared:error-location-cleared)
    string(REPLACE ":" ";" case "${case}")
    list(GET case 0 test)
    list(GET case 1 arg)
    add_test(NAME CApi.${test} COMMAND test_capi_abi ${arg} ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(CApi.${test} PROPERTIES LABELS unit)
  endforeach()
endif()

# Programs built against the 0.1.0 header (tests/abi/dcurves_0_1_0.h, structs
# without a size) keep working with this library. tests/abi/consumer.c is
# compiled against that header alone (an object library: no dcurves include
# folder on its command line) and against today's; both link today's library
# and must print the same transcript.
if(TARGET dcurves_capi)
  set(abi ${CMAKE_CURRENT_SOURCE_DIR}/abi)
  add_library(abi_consumer_0_1_0_obj OBJECT abi/consumer.c)
  target_compile_definitions(abi_consumer_0_1_0_obj PRIVATE DCV_ABI_OLD_HEADER)
  add_executable(abi_consumer_0_1_0 $<TARGET_OBJECTS:abi_consumer_0_1_0_obj>)
  add_executable(abi_consumer_new abi/consumer.c)
  foreach(t abi_consumer_0_1_0_obj abi_consumer_0_1_0 abi_consumer_new)
    set_target_properties(${t} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON LINKER_LANGUAGE CXX)
  endforeach()
  target_link_libraries(abi_consumer_0_1_0 PRIVATE dcurves::capi m)
  target_link_libraries(abi_consumer_new PRIVATE dcurves::capi m)
  set(sample ${PROJECT_SOURCE_DIR}/samples/two-sides.svg)
  add_test(NAME Abi.OldConsumer COMMAND abi_consumer_0_1_0 ${sample} ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME Abi.OldMatchesNew COMMAND ${CMAKE_COMMAND}
    -DOLD=$<TARGET_FILE:abi_consumer_0_1_0> -DNEW=$<TARGET_FILE:abi_consumer_new>
    -DSAMPLE=${sample} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/abi -P ${abi}/compare.cmake)
  # Every 0.1.0 function is still defined, under its name.
  add_test(NAME Abi.OldSymbolsDefined COMMAND ${CMAKE_COMMAND} -DHEADER=${abi}/dcurves_0_1_0.h
    -DLIB=$<TARGET_FILE:dcurves_capi> -DNM=${CMAKE_NM} -P ${abi}/symbols.cmake)
  set_tests_properties(Abi.OldConsumer Abi.OldMatchesNew Abi.OldSymbolsDefined PROPERTIES LABELS unit)

  # The shared library swapped under a program: the old consumer is linked
  # against a stand-in of 0.1.0's libdcurves_capi.so (same soname, exactly
  # the 0.1.0 functions: tests/abi/stub_0_1_0.c) and run with today's found
  # first on LD_LIBRARY_PATH. The dynamic linker binds by soname and symbol
  # name only (neither library has symbol versions), so this is what a
  # binary linked against the real 0.1.0 library meets when only the .so is
  # replaced. The stand-in's functions all fail: the transcript shows which
  # library ran.
  if(BUILD_SHARED_LIBS)
    add_library(abi_stub_0_1_0 SHARED abi/stub_0_1_0.c)
    set_target_properties(abi_stub_0_1_0 PROPERTIES OUTPUT_NAME dcurves_capi C_STANDARD 11
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/abi-stub)
    target_compile_options(abi_stub_0_1_0 PRIVATE -Wno-unused-parameter)
    get_target_property(soversion dcurves_capi SOVERSION)
    if(soversion)
      set_target_properties(abi_stub_0_1_0 PROPERTIES SOVERSION ${soversion})
    endif()
    add_executable(abi_consumer_0_1_0_swap $<TARGET_OBJECTS:abi_consumer_0_1_0_obj>)
    set_target_properties(abi_consumer_0_1_0_swap PROPERTIES LINKER_LANGUAGE C SKIP_BUILD_RPATH ON)
    target_link_libraries(abi_consumer_0_1_0_swap PRIVATE abi_stub_0_1_0 m)
    add_test(NAME Abi.SharedLibrarySwap COMMAND ${CMAKE_COMMAND}
      -DOLD=$<TARGET_FILE:abi_consumer_0_1_0_swap> -DNEW=$<TARGET_FILE:abi_consumer_new>
      -DSAMPLE=${sample} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/abi-swap -P ${abi}/compare.cmake)
    set_tests_properties(Abi.SharedLibrarySwap PROPERTIES LABELS unit
      ENVIRONMENT "LD_LIBRARY_PATH=$<TARGET_FILE_DIR:dcurves_capi>")
  endif()
endif()

# A consumer project built against the installed tree, from a clean folder
# (CMake package and pkg-config): tests/consumer/run.cmake.
if(TARGET dcurves_capi)
  add_test(NAME Install.ConsumerBuilds COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DCC=${CMAKE_C_COMPILER} -DCXX=${CMAKE_CXX_COMPILER}
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DPC_STATIC=$<IF:$<BOOL:${BUILD_SHARED_LIBS}>,,--static> -DSANITIZE=${DCURVES_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  # dcurves_install: it and Package.InstallsAndRuns install this build tree
  # (cmake --install, cpack), one at a time.
  set_tests_properties(Install.ConsumerBuilds PROPERTIES LABELS slow TIMEOUT 600
    RESOURCE_LOCK dcurves_install)
endif()

# The Debian package of a shared build (cmake/Packaging.cmake): cpack, then
# the package extracted into a scratch root and run (tests/package/check_deb.sh).
if(BUILD_SHARED_LIBS AND TARGET dcurves_capi)
  # What the package must hold: each library's SONAME file and each plugin.
  set(_libs "")
  get_property(_modules GLOBAL PROPERTY DCURVES_MODULES)
  foreach(m ${_modules})
    string(APPEND _libs " $<TARGET_SONAME_FILE_NAME:dcurves_${m}>")
  endforeach()
  set(_plugins "")
  get_property(_plugin_targets GLOBAL PROPERTY DCURVES_PLUGINS)
  foreach(p ${_plugin_targets})
    string(APPEND _plugins " $<TARGET_FILE_NAME:${p}>")
  endforeach()
  add_test(NAME Package.InstallsAndRuns COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/check_deb.sh
    ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package "${DCURVES_PYTHON}")
  set_tests_properties(Package.InstallsAndRuns PROPERTIES LABELS slow TIMEOUT 600
    RESOURCE_LOCK dcurves_install
    ENVIRONMENT "CC=${CMAKE_C_COMPILER};CMAKE=${CMAKE_COMMAND};CPACK=${CMAKE_CPACK_COMMAND};DCURVES_LIBS=${_libs};DCURVES_PLUGINS=${_plugins}")
endif()

# The generated manual and completions (cli/docgen.cpp): built before the
# test; the vision commands' pages exist only where the plugin is built.
if(TARGET test_cli_docs)
  add_dependencies(test_cli_docs dcurves_docs)
  target_compile_definitions(test_cli_docs PRIVATE DCURVES_CMAKE="${CMAKE_COMMAND}"
    DCURVES_INSTALL_MANDIR="${CMAKE_INSTALL_MANDIR}" DCURVES_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")
  if(TARGET dcurves_plugin_vision)
    target_compile_definitions(test_cli_docs PRIVATE DCURVES_DOCS_VISION)
  endif()
endif()

# The browser build (web/) in Debian's headless Chromium against the native
# renderer and writer (tests/web/browser_test.py; exit 77: no Chromium).
if(DCURVES_WEB)
  if(Python_EXECUTABLE)
    set(_web_python ${Python_EXECUTABLE})
  else()
    set(_web_python /usr/bin/python3)
  endif()
  foreach(case api threads viewer-samples viewer-zoom viewer-error element size)
    add_test(NAME Web.${case} COMMAND ${_web_python} ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.py ${case}
      --dist ${DCURVES_WEB_DIST} --dcurves $<TARGET_FILE:dcurves_cli>)
    set_tests_properties(Web.${case} PROPERTIES LABELS web SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
