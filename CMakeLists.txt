cmake_minimum_required(VERSION 3.25)
project(mpcves VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# Release by default, with CMake's own flags for it (-O3 -DNDEBUG with GCC); any other type or
# CMAKE_C_FLAGS_<TYPE> can be chosen on the command line. RelWithDebInfo (-O2 -g -DNDEBUG) is the
# closest to the -O2 -g this file used to force, for profiling or debugging an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Debug, Release, RelWithDebInfo, MinSizeRel)" FORCE)
endif()

# Load balance of the vesicle owner's slab: the C code reads this macro and has no default of its own.
set(MPCVES_MEMBRANE_COST 0.19 CACHE STRING
    "cost of one membrane bead substep in units of one solvent particle update, for the load balance of the vesicle owner's slab")
set(MPCVES_CHECK_COST 0.76 CACHE STRING
    "cost of one of the normal coupling's checks per bead in units of one solvent particle update, for the same")
foreach(cost MPCVES_MEMBRANE_COST MPCVES_CHECK_COST)
  if(NOT ${cost} MATCHES "^([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$")
    message(FATAL_ERROR "${cost} = '${${cost}}' is not a non-negative number")
  endif()
endforeach()

find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "mpcves needs a parallel (MPI) build of HDF5; on Debian: apt-get install libhdf5-openmpi-dev")
endif()
# FindHDF5 (CMake >= 3.19) defines the imported target HDF5::HDF5 with the include directories,
# definitions and libraries; an HDF5 found otherwise (e.g. through hdf5-config.cmake) may only
# set the variables.
add_library(mpcves_hdf5 INTERFACE)
if(TARGET HDF5::HDF5)
  target_link_libraries(mpcves_hdf5 INTERFACE HDF5::HDF5)
else()
  target_include_directories(mpcves_hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_compile_options(mpcves_hdf5 INTERFACE ${HDF5_DEFINITIONS} ${HDF5_C_DEFINITIONS})
  target_link_libraries(mpcves_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
endif()
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CHECK IMPORTED_TARGET check)

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
# No errno from sqrt and friends (the code never reads it): without this GCC keeps a branch to the
# library after each sqrt, and loops with one do not vectorize (membrane_forces: 2x).
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-math-errno)
endif()

# Every source but main.c: the tests link the same code as the program.
file(GLOB MPCCORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
list(REMOVE_ITEM MPCCORE_SOURCES ${PROJECT_SOURCE_DIR}/src/main.c)
add_library(mpccore STATIC ${MPCCORE_SOURCES})
target_include_directories(mpccore PUBLIC src)
# The collision's Gaussians (rng_gaussian_pairs): glibc's vector log and cos are declared for the
# vectorizer only under -ffast-math. This file only; the program is not linked with it (no
# flush-to-zero).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/rng.c PROPERTIES COMPILE_OPTIONS -ffast-math)
endif()
target_compile_definitions(mpccore PUBLIC _DEFAULT_SOURCE MPCVES_VERSION="${PROJECT_VERSION}"
  MPCVES_MEMBRANE_COST=${MPCVES_MEMBRANE_COST} MPCVES_CHECK_COST=${MPCVES_CHECK_COST})
target_link_libraries(mpccore PUBLIC MPI::MPI_C mpcves_hdf5 GSL::gsl
  PkgConfig::FFTW3 PkgConfig::INIH m)

add_executable(mpcves src/main.c)
target_link_libraries(mpcves PRIVATE mpccore)
# The floor analysis's bandwidth and generator speed (docs/speed.md; tools/bench --floor).
add_executable(floor tools/floor.c)
target_link_libraries(floor PRIVATE mpccore)

# cmake --install build [--prefix DIR]: the program, the analysis tools and the scenes. The Python
# tools import mpcves_h5.py from their own directory, so they stay together in share/mpcves/tools
# (not bin); tools/setup and tools/bench work on the source tree and are not installed.
include(GNUInstallDirs)
install(TARGETS mpcves RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB MPCVES_TOOLS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.py)
install(PROGRAMS ${MPCVES_TOOLS} DESTINATION ${CMAKE_INSTALL_DATADIR}/mpcves/tools)
file(GLOB MPCVES_SCENES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/input/*.ini)
install(FILES ${MPCVES_SCENES} DESTINATION ${CMAKE_INSTALL_DATADIR}/mpcves/input)

enable_testing()
if(CHECK_FOUND)
  add_subdirectory(tests)
else()
  message(WARNING "Check not found: tests are not built (apt-get install check)")
endif()
