cmake_minimum_required(VERSION 3.25)

# Components. The DEM engine needs only the C++ standard library; its HDF5/VTK
# output and the parameter-file front end are separate targets so that a user
# builds only what a scene requires.
option(GOUGE_WITH_DEM       "The DEM engine, its output and the gouge dem command" ON)
option(GOUGE_WITH_DEALII    "Parameter files (deal.II ParameterHandler) and the gouge command line" ON)
option(GOUGE_WITH_CONTINUUM "Cosserat finite-element model (deal.II, PETSc, SUNDIALS)" ON)
option(GOUGE_WITH_COUPLING  "Calibration and comparison of the FE model with the DEM (Ceres, Eigen)" ON)
option(GOUGE_WITH_VTK       "VTK output of snapshots for ParaView" ON)
option(GOUGE_WITH_TESTS     "Unit, physics and regression tests" ON)
option(GOUGE_WITH_BENCHMARKS "Benchmarks (Google Benchmark and timed drivers)" ON)
option(GOUGE_SANITIZE       "Build with AddressSanitizer and UBSan" OFF)
option(GOUGE_NATIVE         "Optimise the DEM engine for this machine's CPU (-march=native)" ON)

if(GOUGE_WITH_CONTINUUM AND NOT GOUGE_WITH_DEALII)
  message(FATAL_ERROR "GOUGE_WITH_CONTINUUM=ON needs GOUGE_WITH_DEALII=ON")
endif()

# The FE model needs deal.II; the parameter files and the gouge command line use it too,
# but an engine-alone build (-DGOUGE_WITH_CONTINUUM=OFF -DGOUGE_WITH_COUPLING=OFF) on a
# machine without deal.II builds the libraries without them.
if(GOUGE_WITH_DEALII AND GOUGE_WITH_CONTINUUM)
  find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
elseif(GOUGE_WITH_DEALII)
  find_package(deal.II 9.4 QUIET HINTS /usr/share/cmake/deal.II)
  if(NOT deal.II_FOUND)
    message(STATUS "deal.II not found: no parameter files and no gouge command line (GOUGE_WITH_DEALII=OFF)")
    set(GOUGE_WITH_DEALII OFF CACHE BOOL "Parameter files (deal.II ParameterHandler) and the gouge command line" FORCE)
  endif()
endif()

project(gouge VERSION 0.2.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

foreach(option WITH_DEM WITH_DEALII WITH_CONTINUUM WITH_COUPLING WITH_VTK WITH_TESTS WITH_BENCHMARKS SANITIZE NATIVE)
  message(STATUS "GOUGE_${option} = ${GOUGE_${option}}")
endforeach()

# Warnings are errors for project code only (not for third-party headers).
add_library(gouge_warnings INTERFACE)
# Exported empty (it is linked privately by the installed static libraries).
target_compile_options(gouge_warnings INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Werror>)

if(GOUGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# HDF5: the OpenMPI flavour, the one deal.II links, so that one process never
# loads two HDF5 libraries (see TOOLCHAIN.md).
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C)

include(GNUInstallDirs)
# Headers are included as "dem/shear_cell.hpp", from the source tree when building and
# from include/gouge when installed; the generated io/version.hpp from the build tree.
set(GOUGE_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated)
set(GOUGE_INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${GOUGE_GENERATED_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gouge>)
configure_file(io/version.hpp.in ${GOUGE_GENERATED_INCLUDE_DIR}/io/version.hpp @ONLY)

# deal.II's headers and library, without the flags deal_ii_setup_target
# would force on every dependent target (it adds -std=c++17).
if(GOUGE_WITH_DEALII)
  include(${DEAL_II_TARGET_CONFIG})       # deal.ii / deal.ii.g, visible to every folder
  set(DEAL_II_TARGET_CONFIG_INCLUDED TRUE)  # so deal_ii_setup_target does not include it again
  add_library(gouge_dealii INTERFACE)
  target_include_directories(gouge_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
  # The flavour deal_ii_setup_target picks for the FE targets, so that a process loads
  # one deal.II: the checked libdeal.ii.g in a Debug build, the optimised one otherwise
  # (a Debug build linking the optimised one here loaded both: found by LeakSanitizer
  # in the fuzz tier).
  target_link_libraries(gouge_dealii INTERFACE
    $<IF:$<CONFIG:Debug>,${DEAL_II_TARGET_DEBUG},${DEAL_II_TARGET_RELEASE}>)
  target_compile_definitions(gouge_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS}
    $<IF:$<CONFIG:Debug>,${DEAL_II_USER_DEFINITIONS_DEBUG},${DEAL_II_USER_DEFINITIONS_RELEASE}>)
endif()

if(GOUGE_WITH_VTK)
  find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
endif()

if(GOUGE_WITH_DEM OR GOUGE_WITH_CONTINUUM)
  add_subdirectory(io)
endif()
if(GOUGE_WITH_DEM)
  add_subdirectory(stats)
endif()
if(GOUGE_WITH_DEM)
  add_subdirectory(dem)
  add_subdirectory(homogenization)
endif()
# The continuum's deal.II-free core builds with the DEM too (later stages read fe.h5
# with it); the FE model itself only with GOUGE_WITH_CONTINUUM.
if(GOUGE_WITH_DEM OR GOUGE_WITH_CONTINUUM)
  add_subdirectory(continuum)
endif()
if((GOUGE_WITH_DEM OR GOUGE_WITH_CONTINUUM) AND GOUGE_WITH_COUPLING)
  add_subdirectory(coupling)
endif()
if(GOUGE_WITH_DEM OR GOUGE_WITH_CONTINUUM)
  add_subdirectory(apps)
endif()

# cmake --install: libraries, headers, gouge and GougeConfig.cmake (cmake/install.cmake).
include(cmake/install.cmake)

if(GOUGE_WITH_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GOUGE_WITH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
