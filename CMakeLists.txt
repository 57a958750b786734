# phigamma: jammed packings of 2D disks and circulo-lines in the (phi, gamma) plane.
cmake_minimum_required(VERSION 3.20)
# C is needed by FindHDF5 (its C component probes with the C compiler).
project(phigamma VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PHIGAMMA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PHIGAMMA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PHIGAMMA_WITH_MPI "Build MPI support for ensembles" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(GSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(PHIGAMMA_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

add_subdirectory(src)
add_subdirectory(apps)

if(PHIGAMMA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
