cmake_minimum_required(VERSION 3.25)
project(mbtrack VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the renderer is the hot path and debug builds are ~20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The layer libraries go into the Python module (a shared object) and into other projects' shared
# libraries (the CMake package), so their code must be position independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(MBTRACK_NATIVE "Tune for this machine's CPU (-march=native); binaries are then not portable" OFF)
option(MBTRACK_BASELINE_ISA "Compile the pixel loops for the x86-64 baseline only, without their AVX2 clones (to compare the two paths: scripts/isa_compare.sh)" OFF)
option(MBTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MBTRACK_BUILD_TESTS "Build the unit tests" ON)
option(MBTRACK_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
option(MBTRACK_PYTHON "Build the Python module (when Python 3 and pybind11 are found)" ON)
option(MBTRACK_OPENNI2 "Live and recorded depth cameras through OpenNI2 (when libopenni2-dev is found)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
# libdeflate (Debian: libdeflate-dev), the whole-buffer inflater of the PNG decoder's fast path
# (io/png_decoder.h). Linked by its path, so the installed package needs no target for it.
find_path(MBTRACK_LIBDEFLATE_INCLUDE_DIR libdeflate.h)
find_library(MBTRACK_LIBDEFLATE_LIBRARY deflate)
if(NOT MBTRACK_LIBDEFLATE_INCLUDE_DIR OR NOT MBTRACK_LIBDEFLATE_LIBRARY)
  message(FATAL_ERROR "mbtrack: libdeflate not found (Debian: libdeflate-dev; scripts/install_deps.sh installs it)")
endif()

# OpenNI2 (Debian: libopenni2-dev) is optional: without it `openni:` and .oni inputs give a clear
# error and everything else is the same. Its pkg-config file when there is one, else a search.
set(MBTRACK_OPENNI2_FOUND OFF)
if(MBTRACK_OPENNI2)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(OPENNI2 QUIET libopenni2)
  endif()
  if(OPENNI2_FOUND AND OPENNI2_LINK_LIBRARIES)
    set(MBTRACK_OPENNI2_INCLUDE_DIRS ${OPENNI2_INCLUDE_DIRS})
    set(MBTRACK_OPENNI2_LIBRARIES ${OPENNI2_LINK_LIBRARIES})
  else()
    find_path(MBTRACK_OPENNI2_INCLUDE_DIRS OpenNI.h PATH_SUFFIXES openni2)
    find_library(MBTRACK_OPENNI2_LIBRARIES OpenNI2)
  endif()
  if(MBTRACK_OPENNI2_INCLUDE_DIRS AND MBTRACK_OPENNI2_LIBRARIES)
    set(MBTRACK_OPENNI2_FOUND ON)
    message(STATUS "mbtrack: OpenNI2 cameras and .oni recordings: ${MBTRACK_OPENNI2_LIBRARIES}")
  else()
    message(STATUS "mbtrack: OpenNI2 not found: openni: and .oni inputs are not built (Debian: libopenni2-dev)")
  endif()
else()
  message(STATUS "mbtrack: OpenNI2 off (-DMBTRACK_OPENNI2=OFF): openni: and .oni inputs are not built")
endif()

# Warnings are errors in project code only (not in third-party headers, which are SYSTEM).
set(MBTRACK_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror)
# No errno from sqrt and no FP traps: lets the pixel loops vectorise; IEEE results are unchanged.
# Position-independent code keeps inlining across a file's own functions: nothing of mbtrack is
# meant to be interposed.
set(MBTRACK_OPT_FLAGS -fno-math-errno -fno-trapping-math -fno-semantic-interposition)
if(MBTRACK_NATIVE)
  list(APPEND MBTRACK_OPT_FLAGS -march=native)
  add_compile_definitions(MBTRACK_NATIVE)
endif()
if(MBTRACK_BASELINE_ISA)
  add_compile_definitions(MBTRACK_BASELINE_ISA)
endif()
if(MBTRACK_SANITIZE)
  list(APPEND MBTRACK_OPT_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MBTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MBTRACK_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  list(APPEND MBTRACK_OPT_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
       -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per layer (src/<layer>/*.cc minus *_test.cc), linked to the layers below it,
# so an include that points upward fails to link. Tests of a layer (src/<layer>/*_test.cc) go
# into one GoogleTest binary per layer: mbtrack_<layer>_tests.
function(mbtrack_add_layer layer)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.cc)
  file(GLOB tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*_test.cc)
  if(tests)
    list(REMOVE_ITEM sources ${tests})
  endif()
  if(sources)
    add_library(mbtrack_${layer} STATIC ${sources})
    target_include_directories(mbtrack_${layer} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_compile_options(mbtrack_${layer} PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
    target_link_libraries(mbtrack_${layer} PUBLIC ${ARG_DEPS})
  else()  # a header-only layer
    add_library(mbtrack_${layer} INTERFACE)
    target_include_directories(mbtrack_${layer} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(mbtrack_${layer} INTERFACE ${ARG_DEPS})
  endif()
  set_target_properties(mbtrack_${layer} PROPERTIES EXPORT_NAME ${layer})  # mbtrack::<layer>
  if(MBTRACK_BUILD_TESTS AND tests)
    add_executable(mbtrack_${layer}_tests ${tests})
    target_compile_options(mbtrack_${layer}_tests PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
    target_link_libraries(mbtrack_${layer}_tests PRIVATE mbtrack_${layer} mbtrack_testing GTest::gtest_main)
    gtest_discover_tests(mbtrack_${layer}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${layer})
  endif()
endfunction()

if(MBTRACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_library(mbtrack_testing INTERFACE)
  target_include_directories(mbtrack_testing INTERFACE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(mbtrack_testing INTERFACE
                             MBTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Skin classification bins colours with float arithmetic in a vectorised clone and in scalar
# code; without multiply-add contraction both round alike (observe/skin_model.cc).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/observe/skin_model.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# Layers, bottom to top (see README "Architecture").
mbtrack_add_layer(core DEPS Eigen3::Eigen TBB::tbb)
mbtrack_add_layer(model DEPS mbtrack_core)
mbtrack_add_layer(render DEPS mbtrack_model)
mbtrack_add_layer(optimize DEPS mbtrack_core)
mbtrack_add_layer(physics DEPS mbtrack_optimize)
mbtrack_add_layer(observe DEPS mbtrack_core mbtrack_physics OpenCV::core OpenCV::imgproc)
mbtrack_add_layer(objective DEPS mbtrack_render mbtrack_observe mbtrack_optimize)
mbtrack_add_layer(track DEPS mbtrack_objective mbtrack_optimize)
mbtrack_add_layer(io DEPS mbtrack_track mbtrack_physics nlohmann_json::nlohmann_json
                  OpenCV::core OpenCV::imgproc
                  OpenCV::imgcodecs OpenCV::videoio)
target_include_directories(mbtrack_io SYSTEM PRIVATE ${MBTRACK_LIBDEFLATE_INCLUDE_DIR})
target_link_libraries(mbtrack_io PRIVATE ${MBTRACK_LIBDEFLATE_LIBRARY})
mbtrack_add_layer(eval DEPS mbtrack_io)
mbtrack_add_layer(synth DEPS mbtrack_io)
mbtrack_add_layer(experiments DEPS mbtrack_synth)
mbtrack_add_layer(apps DEPS mbtrack_experiments mbtrack_eval CLI11::CLI11)
if(MBTRACK_OPENNI2_FOUND)
  # Only the OpenNI source sees OpenNI's headers (as system headers: they are not -Werror clean).
  # The library is linked by its path, so the installed package needs no OpenNI2 target.
  set(openni_source ${PROJECT_SOURCE_DIR}/src/io/openni_source.cc)
  set_property(SOURCE ${openni_source} APPEND PROPERTY COMPILE_DEFINITIONS MBTRACK_HAVE_OPENNI2)
  foreach(dir ${MBTRACK_OPENNI2_INCLUDE_DIRS})
    set_property(SOURCE ${openni_source} APPEND PROPERTY COMPILE_OPTIONS -isystem${dir})
  endforeach()
  target_link_libraries(mbtrack_io PRIVATE ${MBTRACK_OPENNI2_LIBRARIES})
  list(JOIN MBTRACK_OPENNI2_LIBRARIES " " MBTRACK_PC_OPENNI2_LIBS)
  if(MBTRACK_BUILD_TESTS)
    # The io and apps tests open OpenNI2's DummyDevice (tests/mbtrack_testing/openni_leaks.h);
    # the io and command-line tests also record it into .oni files (mbtrack_testing/dummy_oni.h).
    add_executable(mbtrack_make_dummy_oni ${PROJECT_SOURCE_DIR}/tests/tools/make_dummy_oni.cc)
    foreach(target mbtrack_io_tests mbtrack_apps_tests mbtrack_make_dummy_oni)
      foreach(dir ${MBTRACK_OPENNI2_INCLUDE_DIRS})
        target_compile_options(${target} PRIVATE -isystem${dir})
      endforeach()
      target_compile_options(${target} PRIVATE ${MBTRACK_WARNINGS})
      target_compile_definitions(${target} PRIVATE MBTRACK_HAVE_OPENNI2)
      target_link_libraries(${target} PRIVATE mbtrack_testing ${MBTRACK_OPENNI2_LIBRARIES})
    endforeach()
  endif()
endif()

add_executable(mbtrack ${PROJECT_SOURCE_DIR}/tools/mbtrack.cc)
target_compile_options(mbtrack PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
target_link_libraries(mbtrack PRIVATE mbtrack_apps)

# The CMake package (find_package(mbtrack) -> mbtrack::mbtrack, every library below the CLI) and
# a pkg-config file; tests/consumer builds a project against the installed tree.
set(MBTRACK_LIBRARY_LAYERS experiments synth eval io track objective observe physics optimize render model core)  # top first
add_library(mbtrack_umbrella INTERFACE)
target_link_libraries(mbtrack_umbrella INTERFACE mbtrack_experiments mbtrack_eval)
set_target_properties(mbtrack_umbrella PROPERTIES EXPORT_NAME mbtrack)
add_library(mbtrack::mbtrack ALIAS mbtrack_umbrella)
list(TRANSFORM MBTRACK_LIBRARY_LAYERS PREPEND mbtrack_ OUTPUT_VARIABLE mbtrack_library_targets)
install(TARGETS ${mbtrack_library_targets} mbtrack_umbrella EXPORT mbtrackTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mbtrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mbtrack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(mbtrack_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/mbtrack)
install(EXPORT mbtrackTargets NAMESPACE mbtrack:: DESTINATION ${mbtrack_cmake_dir})
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mbtrackConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mbtrackConfig.cmake INSTALL_DESTINATION ${mbtrack_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mbtrackConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mbtrackConfig.cmake ${PROJECT_BINARY_DIR}/mbtrackConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindOpenCVModules.cmake DESTINATION ${mbtrack_cmake_dir})
list(TRANSFORM MBTRACK_LIBRARY_LAYERS PREPEND -lmbtrack_ OUTPUT_VARIABLE MBTRACK_PC_LIBS)
list(JOIN MBTRACK_PC_LIBS " " MBTRACK_PC_LIBS)
# Relocatable: the prefix is found from the .pc file's own folder (cmake --install --prefix P).
file(RELATIVE_PATH MBTRACK_PC_PREFIX /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
string(REGEX REPLACE "/$" "" MBTRACK_PC_PREFIX "${MBTRACK_PC_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/mbtrack.pc.in ${PROJECT_BINARY_DIR}/mbtrack.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/mbtrack.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Python module (src/python): the package build/python/mbtrack, optional so the C++ build
# never depends on Python. pybind11 uses the Python found here.
if(MBTRACK_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
endif()
if(MBTRACK_PYTHON AND Python3_FOUND AND pybind11_FOUND)
  set(MBTRACK_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
  file(GLOB python_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/python/*.cc)
  pybind11_add_module(mbtrack_python ${python_sources})
  set_target_properties(mbtrack_python PROPERTIES OUTPUT_NAME _mbtrack
                        LIBRARY_OUTPUT_DIRECTORY ${MBTRACK_PYTHON_DIR}/mbtrack)
  target_compile_options(mbtrack_python PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
  target_link_libraries(mbtrack_python PRIVATE mbtrack_io)
  # The package's pure-Python files and type stubs, copied beside the compiled module.
  file(GLOB python_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/python/mbtrack/*)
  foreach(f ${python_files})
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${MBTRACK_PYTHON_DIR}/mbtrack/${name} COPYONLY)
  endforeach()
  # cmake --install: PREFIX/lib/pythonX.Y/site-packages/mbtrack (PYTHONPATH to it).
  set(MBTRACK_PYTHON_INSTALL_DIR
      ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages/mbtrack)
  install(TARGETS mbtrack_python LIBRARY DESTINATION ${MBTRACK_PYTHON_INSTALL_DIR})
  install(FILES ${python_files} DESTINATION ${MBTRACK_PYTHON_INSTALL_DIR})
  file(WRITE ${PROJECT_BINARY_DIR}/python_interpreter.txt "${Python3_EXECUTABLE}\n")
  message(STATUS "mbtrack: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}) in ${MBTRACK_PYTHON_DIR}")
elseif(MBTRACK_PYTHON)
  file(REMOVE ${PROJECT_BINARY_DIR}/python_interpreter.txt)
  message(STATUS "mbtrack: Python module not built: needs Python 3 with its development files and "
                 "pybind11 (Debian: python3-dev pybind11-dev)")
endif()

# Micro-benchmarks of the hot paths (Google Benchmark). mbtrack_benchmarks links no OpenCV video
# I/O, so valgrind can run it (scripts/count_instructions.sh; docs/performance.md says why); the
# file readers' benchmarks (bench/io) are a second binary.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cc)
  add_executable(mbtrack_benchmarks ${bench_sources})
  target_compile_options(mbtrack_benchmarks PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
  target_link_libraries(mbtrack_benchmarks PRIVATE mbtrack_track benchmark::benchmark)
  file(GLOB io_bench_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/io/*.cc)
  add_executable(mbtrack_io_benchmarks ${io_bench_sources})
  target_compile_options(mbtrack_io_benchmarks PRIVATE ${MBTRACK_WARNINGS} ${MBTRACK_OPT_FLAGS})
  target_link_libraries(mbtrack_io_benchmarks PRIVATE mbtrack_io benchmark::benchmark benchmark::benchmark_main)
endif()

if(MBTRACK_FUZZ)
  add_subdirectory(fuzz)
endif()

if(MBTRACK_BUILD_TESTS)
  # End-to-end tests of the command-line tool (bad input, exit codes, outputs).
  add_test(NAME cli_end_to_end
           COMMAND ${CMAKE_COMMAND} -E env MBTRACK=$<TARGET_FILE:mbtrack>
                   bash ${PROJECT_SOURCE_DIR}/tests/cli_test.sh)
  set_tests_properties(cli_end_to_end PROPERTIES LABELS cli TIMEOUT 900)
  # Cameras and recordings: without OpenNI2 the commands must say so (tests/cli_tests/openni.sh).
  if(MBTRACK_OPENNI2_FOUND)
    set_property(TEST cli_end_to_end APPEND PROPERTY ENVIRONMENT MBTRACK_OPENNI2=1
                 MBTRACK_MAKE_DUMMY_ONI=$<TARGET_FILE:mbtrack_make_dummy_oni>)
  else()
    set_property(TEST cli_end_to_end APPEND PROPERTY ENVIRONMENT MBTRACK_OPENNI2=0)
  endif()
  # The installed package: install into a temporary prefix, build tests/consumer against it.
  add_test(NAME package_consumer
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/consumer/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 300)
endif()
