cmake_minimum_required(VERSION 3.18)
project(thermodem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Results must be bit-identical across thread counts and runs: no -ffast-math, and no
# floating-point contraction that the compiler might apply differently in two code paths.
# The engine's targets carry these flags to whoever compiles its inline headers (the beam law,
# the ramp), installed or not (libdem/CMakeLists.txt).
set(THERMODEM_DETERMINISM_FLAGS -ffp-contract=off)
add_compile_options(-Wall -Wextra ${THERMODEM_DETERMINISM_FLAGS})
include(GNUInstallDirs)

# Sanitizer and fuzzing builds (clang; tools/sanitize.sh and tools/fuzz.sh make them, and
# docs/reliability.md says what they run). Every target, the FMU and the Python module
# included, is built with -fsanitize=<THERMODEM_SANITIZE> at -O1 with debug information; the
# tests run with the options of tools/sanitizers/ and write every report to
# <build>/sanitizer-reports/ as well (sanitizer_env below), which the scripts require empty.
set(THERMODEM_SANITIZE "" CACHE STRING
    "build with -fsanitize=<list>, e.g. address,undefined or thread (clang; tools/sanitize.sh)")
option(THERMODEM_FUZZ "build the libFuzzer targets of tests/fuzz and their short runs (ctest label fuzz; needs THERMODEM_SANITIZE; tools/fuzz.sh)" OFF)
if((THERMODEM_SANITIZE OR THERMODEM_FUZZ) AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "THERMODEM_SANITIZE and THERMODEM_FUZZ need clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang "
                      "(tools/sanitize.sh and tools/fuzz.sh do this)")
endif()
if(THERMODEM_FUZZ AND NOT THERMODEM_SANITIZE MATCHES "address")
  message(FATAL_ERROR "THERMODEM_FUZZ needs THERMODEM_SANITIZE=address,undefined (the fuzz targets find faults through ASan and UBSan)")
endif()
if(THERMODEM_SANITIZE)
  add_compile_options(-fsanitize=${THERMODEM_SANITIZE} -fno-omit-frame-pointer -O1 -g)
  if(THERMODEM_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${THERMODEM_SANITIZE})
endif()

# Line and branch coverage of the suite (g++ --coverage; tools/coverage.sh builds it and prints
# gcovr's figures). At -O1, not -O0: unoptimised, the engine is some 30 times slower and the FMI
# tests pass their 900 s timeout (a timed-out test writes no counts); -O1 keeps lines mapped.
option(THERMODEM_COVERAGE "build with g++ --coverage for gcovr (tools/coverage.sh)" OFF)
if(THERMODEM_COVERAGE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "THERMODEM_COVERAGE needs g++ (gcov's format; tools/coverage.sh)")
  endif()
  add_compile_options(--coverage -O1 -g)
  add_link_options(--coverage)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.71 REQUIRED COMPONENTS serialization)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# MPI (Debian's libopenmpi-dev) for `thermodem sweep` under mpirun; without it the build works
# and a sweep runs its runs N at a time on one machine (--jobs). On by default when found.
find_package(MPI COMPONENTS C)
option(THERMODEM_MPI "thermodem sweep under mpirun (needs an MPI, e.g. Open MPI)" ${MPI_C_FOUND})
if(THERMODEM_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "THERMODEM_MPI is ON but no MPI was found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
endif()

option(THERMODEM_FMU "Build the FMUs and the FMU importer (thermodem cosim); needs libzip and pugixml" ON)
option(THERMODEM_TESTS "Build the Catch2 tests and register them with ctest" ON)

# The installed headers' layout, in the build tree too: build/include/thermodem/<folder> links
# to libdem/<folder>, to checkpoints/ and to setup/, so the sources include
# "thermodem/core/types.hpp" as a program built on the installed package does, and no folder
# name of ours ("core/", "setup/") lands on a user's include path unprefixed.
set(THERMODEM_INCLUDE_DIR ${CMAKE_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${THERMODEM_INCLUDE_DIR}/thermodem)
file(GLOB engine_folders LIST_DIRECTORIES true RELATIVE ${PROJECT_SOURCE_DIR}/libdem ${PROJECT_SOURCE_DIR}/libdem/*)
foreach(folder ${engine_folders} checkpoints setup)
  set(source ${PROJECT_SOURCE_DIR}/libdem/${folder})
  if(folder MATCHES "^(checkpoints|setup)$")
    set(source ${PROJECT_SOURCE_DIR}/${folder})
  endif()
  if(IS_DIRECTORY ${source})
    file(CREATE_LINK ${source} ${THERMODEM_INCLUDE_DIR}/thermodem/${folder} SYMBOLIC)
  endif()
endforeach()

# One direction, the layers of tools/check_layers.py (a test runs it): the engine and the
# scenario reader (libdem/) <- checkpoints and sample files (checkpoints/) <- the scenario setup
# (setup/) <- the FMUs and the FMU importer (fmi_wrapper/) <- the driver and the Python module
# (tools/).
add_subdirectory(libdem)
add_subdirectory(libdem/static)
add_subdirectory(checkpoints)
add_subdirectory(setup)
add_subdirectory(fmi_wrapper)
add_subdirectory(tools)

option(THERMODEM_PYTHON "Build the Python module thermodem (pybind11-dev, python3-dev; docs/python.md)" ON)
if(THERMODEM_PYTHON)
  add_subdirectory(tools/python)
endif()

# `cmake --install build [--prefix DIR]`: the driver, the engine's libraries and headers
# (include/thermodem/) with a CMake package (find_package(thermodem): thermodem:: targets,
# docs/embedding.md), the FMUs, the Python module (tools/python) and the ParaView script.
install(TARGETS thermodem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS tools/paraview/crack_network.py DESTINATION ${CMAKE_INSTALL_DATADIR}/thermodem/paraview)
include(cmake/install_package.cmake)

if(THERMODEM_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
