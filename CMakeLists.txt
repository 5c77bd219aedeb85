cmake_minimum_required(VERSION 3.25)
project(pmfrag VERSION 0.1.0 LANGUAGES C CXX)

# Options ---------------------------------------------------------------------
option(PMFRAG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PMFRAG_BUILD_BENCH "Build the benchmark programs" ON)
option(PMFRAG_BUILD_FEM "Build the deal.II reference solver (fem_reference/)" ON)
option(PMFRAG_NATIVE "Optimise for the build machine's CPU (-march=native); the binary then only runs on the same machine kind" ON)
option(PMFRAG_BUILD_PYTHON "Build the Python module (import pmfrag; pybind11 from Debian)" ON)
option(PMFRAG_BUILD_FUZZ "Build the libFuzzer targets (fuzz/; Clang only, the 'fuzz' preset)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static libraries are linked into the Python extension (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies (all from Debian, see scripts/setup.sh) ---------------------------
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
# Random networks (pm/random_network*.cpp): CGAL's triangulations (header-only, with GMP/MPFR)
# and voro++ (Debian ships no CMake config for it).
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)
find_library(VORO_LIBRARY voro++ REQUIRED)
add_library(voro::voro UNKNOWN IMPORTED)
set_target_properties(voro::voro PROPERTIES IMPORTED_LOCATION "${VORO_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${VORO_INCLUDE_DIR}")

# One interface target carries warnings and optimisation flags for our own code.
add_library(pmfrag_options INTERFACE)
target_compile_options(pmfrag_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<CONFIG:Release>:-O3 -fno-math-errno>)
if(PMFRAG_NATIVE)
  target_compile_options(pmfrag_options INTERFACE $<$<CONFIG:Release>:-march=native>)
endif()

include(cmake/PmfragHelpers.cmake)

add_subdirectory(pm)
add_subdirectory(bridge)
add_subdirectory(open)
if(PMFRAG_BUILD_FEM)
  add_subdirectory(fem_reference)
  add_subdirectory(validation)
endif()
add_subdirectory(apps)
if(PMFRAG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PMFRAG_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(PMFRAG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PMFRAG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
