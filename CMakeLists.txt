cmake_minimum_required(VERSION 3.21)
project(wetdem VERSION 0.1.0 DESCRIPTION "Header-only policy-based DEM for wet mixing" LANGUAGES CXX)

option(WETDEM_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(WETDEM_BUILD_BENCH "Build the Google Benchmark micro and scene benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(WETDEM_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(WETDEM_USE_OPENMP "Link OpenMP for its thread-count default (OMP_NUM_THREADS); the passes run on wetdem's own thread team either way" ON)
option(WETDEM_WERROR "Treat warnings as errors in the project's own targets" OFF)

if(PROJECT_IS_TOP_LEVEL)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_program(WETDEM_CCACHE ccache)
  if(WETDEM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${WETDEM_CCACHE})
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(WETDEM_USE_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
endif()

# ---------------------------------------------------------------- the library
add_library(wetdem INTERFACE)
add_library(wetdem::wetdem ALIAS wetdem)
target_compile_features(wetdem INTERFACE cxx_std_20)
target_include_directories(wetdem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wetdem INTERFACE Eigen3::Eigen Boost::headers Threads::Threads)
if(OpenMP_CXX_FOUND)
  target_link_libraries(wetdem INTERFACE OpenMP::OpenMP_CXX)
  set(WETDEM_WITH_OPENMP ON)
else()
  set(WETDEM_WITH_OPENMP OFF)
endif()

# Opt-in: tune for the build machine (examples and benchmarks use it; never forced on users).
# -fno-math-errno lets std::sqrt vectorise in the batched contact loops (wetdem never reads errno).
add_library(wetdem_native INTERFACE)
add_library(wetdem::native ALIAS wetdem_native)
target_compile_options(wetdem_native INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native -fno-math-errno>)

# Project-only warnings.
add_library(wetdem_dev INTERFACE)
target_compile_options(wetdem_dev INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -fno-math-errno $<$<BOOL:${WETDEM_WERROR}>:-Werror>>)

# ---------------------------------------------------------------- install
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS wetdem wetdem_native EXPORT wetdemTargets)
install(EXPORT wetdemTargets NAMESPACE wetdem:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/wetdem)
configure_package_config_file(cmake/wetdemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wetdemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/wetdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wetdemConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wetdemConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/wetdemConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/wetdem)

# ---------------------------------------------------------------- parts
if(WETDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(WETDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WETDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
