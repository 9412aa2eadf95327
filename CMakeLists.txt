cmake_minimum_required(VERSION 3.25)
project(mpcves VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2 -g")

find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "mpcves needs a parallel (MPI) build of HDF5; on Debian: apt-get install libhdf5-openmpi-dev")
endif()
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CHECK IMPORTED_TARGET check)

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)

# The physics and I/O live in one library so that the tests link the same code as the program.
add_library(mpccore STATIC
  src/error.c src/scene.c src/solvent.c src/stream.c src/cells.c src/collide.c
  src/domain.c src/rng.c src/theory.c src/stats.c src/timers.c
  src/h5md.c src/sim.c src/membrane.c src/couple.c src/modes.c src/vesicle.c src/checkpoint.c src/fields.c src/xdmf.c)
target_include_directories(mpccore PUBLIC src ${HDF5_INCLUDE_DIRS})
target_compile_definitions(mpccore PUBLIC _DEFAULT_SOURCE ${HDF5_DEFINITIONS} MPCVES_VERSION="${PROJECT_VERSION}")
target_link_libraries(mpccore PUBLIC MPI::MPI_C ${HDF5_C_LIBRARIES} GSL::gsl
  PkgConfig::FFTW3 PkgConfig::INIH m)

add_executable(mpcves src/main.c)
target_link_libraries(mpcves PRIVATE mpccore)

enable_testing()
if(CHECK_FOUND)
  add_subdirectory(tests)
else()
  message(WARNING "Check not found: tests are not built (apt-get install check)")
endif()
