cmake_minimum_required(VERSION 3.21)
project(ealio VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise, and only when ealio is the top-level project.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(EALIO_BUILD_TESTS "Build the gtest suites" ON)
option(EALIO_BUILD_APPS "Build the command-line tools" ON)
option(EALIO_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
set(EALIO_SANITIZERS "" CACHE STRING "Sanitizers to build with, e.g. address;undefined")
option(EALIO_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only)" OFF)

set(_ealio_sanitizers ${EALIO_SANITIZERS})
if(EALIO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EALIO_BUILD_FUZZERS needs clang for libFuzzer, not "
      "${CMAKE_CXX_COMPILER_ID}; configure with -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does)")
  endif()
  # Everything is built with the fuzzer's coverage instrumentation, and ASan + UBSan unless
  # EALIO_SANITIZERS says otherwise; only the fuzz executables link libFuzzer itself.
  if(NOT _ealio_sanitizers)
    set(_ealio_sanitizers address undefined)
  endif()
  list(PREPEND _ealio_sanitizers fuzzer-no-link)
endif()

if(_ealio_sanitizers)
  list(JOIN _ealio_sanitizers "," _ealio_san)
  add_compile_options(-fsanitize=${_ealio_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_ealio_san})
  # Eigen stops trusting malloc's alignment under AddressSanitizer and then frees with its own
  # header; objects crossing into Debian's uninstrumented Ceres would be freed wrongly.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(cmake/EalioDependencies.cmake)
include(cmake/EalioHelpers.cmake)
find_package(gflags REQUIRED)

# Floors, in order: each folder links only the ones before it (see DESIGN.md).
set(EALIO_MODULES core mapping factors degeneracy io sim eval lio)
add_library(ealio_ealio INTERFACE)
add_library(ealio::ealio ALIAS ealio_ealio)
set_target_properties(ealio_ealio PROPERTIES EXPORT_NAME ealio)
foreach(_module IN LISTS EALIO_MODULES)
  add_subdirectory(${_module})
  if(TARGET ealio_lib_${_module})
    target_link_libraries(ealio_ealio INTERFACE ealio::${_module})
  endif()
endforeach()
install(TARGETS ealio_ealio EXPORT ealioTargets)

if(EALIO_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The live ROS1 node, only where ROS1 is installed; without it nothing else changes.
option(EALIO_BUILD_ROS "Build the live ROS1 node (ros/) when ROS1 is found" ON)
if(EALIO_BUILD_ROS)
  include(cmake/EalioRos1.cmake)
  if(EALIO_ROS1_FOUND)
    add_subdirectory(ros)
  endif()
endif()
if(EALIO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(EALIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(EALIO_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# The package config, so that find_package(ealio) + ealio::ealio works from another project.
include(CMakePackageConfigHelpers)
set(EALIO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ealio)
install(EXPORT ealioTargets NAMESPACE ealio:: DESTINATION ${EALIO_CMAKE_DIR})
configure_package_config_file(cmake/ealioConfig.cmake.in
  "${PROJECT_BINARY_DIR}/ealioConfig.cmake" INSTALL_DESTINATION ${EALIO_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ealioConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ealioConfig.cmake" "${PROJECT_BINARY_DIR}/ealioConfigVersion.cmake"
  cmake/EalioDependencies.cmake DESTINATION ${EALIO_CMAKE_DIR})
if(EXISTS "${PROJECT_SOURCE_DIR}/config")
  install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ealio/config)
endif()
