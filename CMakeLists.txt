# Gesture-speech HMI toolkit: stereo stripe perception (libstereo), knowledge-based planning
# (libplan), the synthetic scene renderer (datasets/synth), tools, tests and benchmarks.
#
# Layers, bottom to top (kept so by target dependencies):
#   stereo::stereo   scene format, calibration, stripes, matching, reconstruction
#   synth::synth     the stripe-scene renderer (depends on stereo for the scene format only)
#   plan::plan       knowledge bases and planner (consumes stereo's plain result types)
#   tools/           thin command-line programs
cmake_minimum_required(VERSION 3.25)
# C is enabled too: PCL's CMake config pulls VTK, whose targets need MPI::MPI_C.
project(StripeHMI VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HMI_BUILD_TESTS "Build the GoogleTest suites (target: hmi_tests)" ON)
option(HMI_BUILD_BENCH "Build the Google Benchmark programs (target: hmi_bench)" ON)
option(HMI_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(HMI_WERROR "Treat warnings in project code as errors" ON)
option(HMI_NATIVE "Compile for this machine's CPU (-march=native)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ProjectOptions)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)

add_subdirectory(libstereo)
add_subdirectory(datasets)
add_subdirectory(libplan)
add_subdirectory(tools)

if(HMI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HMI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HMI_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install rules: find_package(StripeHMI) gives stereo::stereo, synth::synth and plan::plan.
include(CMakePackageConfigHelpers)
foreach(library stereo synth plan)
  install(EXPORT StripeHMI-${library} NAMESPACE ${library}:: FILE StripeHMI-${library}.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/StripeHMI)
endforeach()
configure_package_config_file(cmake/StripeHMIConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/StripeHMIConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/StripeHMI)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/StripeHMIConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/StripeHMIConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/StripeHMIConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/StripeHMI)
