cmake_minimum_required(VERSION 3.16)
project(mortar LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 14)    # 14: brace-initialised structs with default member values
# (17 when the LAMMPS version needs it, below)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The installed liblammps (Debian) and the matching full source headers
# (Debian's source package, fetched by tools/install-deps.sh).
set(LAMMPS_SOURCE_DIR "/opt/mortar-deps/lammps" CACHE PATH
    "LAMMPS source tree whose src/ matches the installed liblammps")
find_package(MPI REQUIRED COMPONENTS CXX)
find_library(LAMMPS_LIBRARY NAMES lammps REQUIRED)
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/fmt/format.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammps.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} has no src/lammps.h and src/fmt/; "
                      "run tools/install-deps.sh or pass -DLAMMPS_SOURCE_DIR=<tree matching ${LAMMPS_LIBRARY}>")
endif()

# The headers must be the library's LAMMPS version: the version string in
# src/version.h against the one compiled into the library.  The version as
# YYYYMMDD is MORTAR_LAMMPS_VERSION, on which lammps_compat.h keys its shims.
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" _mortar_hdr_version REGEX "^#define LAMMPS_VERSION ")
string(REGEX REPLACE "^#define LAMMPS_VERSION \"([^\"]*)\".*" "\\1" _mortar_hdr_version "${_mortar_hdr_version}")
get_filename_component(_mortar_lib_real "${LAMMPS_LIBRARY}" REALPATH)
file(STRINGS "${_mortar_lib_real}" _mortar_lib_version
     REGEX "^[0-9]?[0-9] (Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec) 20[0-9][0-9]$")
list(REMOVE_DUPLICATES _mortar_lib_version)
if(NOT _mortar_lib_version)
  message(FATAL_ERROR "no LAMMPS version string found in ${_mortar_lib_real}: is it liblammps?")
endif()
list(LENGTH _mortar_lib_version _n)
if(_n GREATER 1)
  message(FATAL_ERROR "${_mortar_lib_real} carries several LAMMPS version strings (${_mortar_lib_version}); "
                      "cannot check the headers against it")
endif()
if(NOT _mortar_hdr_version STREQUAL _mortar_lib_version)
  message(FATAL_ERROR "LAMMPS version mismatch: headers ${LAMMPS_SOURCE_DIR}/src are '${_mortar_hdr_version}', "
                      "the library ${_mortar_lib_real} is '${_mortar_lib_version}'. Run tools/install-deps.sh "
                      "(it fetches the source of the installed version) or pass -DLAMMPS_SOURCE_DIR=<matching tree>")
endif()
string(REGEX MATCH "^([0-9]+) ([A-Za-z]+) ([0-9]+)$" _m "${_mortar_hdr_version}")
set(_day "${CMAKE_MATCH_1}")
set(_year "${CMAKE_MATCH_3}")
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND _months "${CMAKE_MATCH_2}" _month)
math(EXPR MORTAR_LAMMPS_VERSION "${_year} * 10000 + (${_month} + 1) * 100 + ${_day}")
message(STATUS "mortar: LAMMPS ${_mortar_hdr_version} (${MORTAR_LAMMPS_VERSION}), library ${_mortar_lib_real}")
# LAMMPS from 2023 on stops in lmptype.h unless it is compiled as C++17
# ("#if __cplusplus < 201703L #error ..."); older ones build with C++14.
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/lmptype.h" _mortar_cxx17 REGEX "__cplusplus < 201703L")
if(_mortar_cxx17)
  set(CMAKE_CXX_STANDARD 17)
  message(STATUS "mortar: C++17 (the LAMMPS ${_mortar_hdr_version} headers require it)")
endif()

# Engine-independent force law (header only).
add_library(mortar_law INTERFACE)
target_include_directories(mortar_law INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src_extension/law)

# Engine-independent glue both adapters share (header only, needs MPI):
# coefficients, history records, the chunked force loop, breaks, the
# time-step report.
add_library(mortar_shared INTERFACE)
target_include_directories(mortar_shared INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src_extension/shared)
target_link_libraries(mortar_shared INTERFACE MPI::MPI_CXX)

# LAMMPS adapter: libmortar + the lmp-mortar driver.
add_library(mortar SHARED
  src_extension/lammps/bond_mortar.cpp
  src_extension/lammps/fix_mortar.cpp
  src_extension/lammps/fix_mortar_bonds.cpp
  src_extension/lammps/fix_mortar_history.cpp
  src_extension/lammps/fix_viscous_sphere.cpp
  src_extension/lammps/fix_damping_cundall.cpp
  src_extension/lammps/damping_scale.cpp
  src_extension/lammps/mortar_register.cpp)
target_include_directories(mortar PUBLIC ${LAMMPS_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src_extension/lammps)
target_compile_definitions(mortar PUBLIC LAMMPS_SMALLBIG MORTAR_LAMMPS_VERSION=${MORTAR_LAMMPS_VERSION})
target_link_libraries(mortar PUBLIC mortar_law mortar_shared ${LAMMPS_LIBRARY} MPI::MPI_CXX)
# -fno-math-errno: sqrt need not set errno, so it stays one instruction.
# -fno-trapping-math: lets the compiler evaluate both sides of a select
# (branch-free failure test), which the bond loop needs to vectorise.
# -fopenmp-simd: honours `#pragma omp simd` without the OpenMP runtime.
# -ffp-contract=off: no fused multiply-adds, so that the vector copies of
# the bond loop round exactly as the scalar code (a bond is created with
# exactly zero stretch; bonded and stock-granular runs stay bit-identical
# where they should); it costs ~3 % of the bond time.
# None of them is fast-math: results follow IEEE arithmetic.
target_compile_options(mortar PRIVATE -Wall -Wextra -Wno-unused-parameter -fno-math-errno
                       -fno-trapping-math -fopenmp-simd -ffp-contract=off)
# The bond loop vectorises across bonds. By default (MORTAR_ARCH empty)
# libmortar is built for the compiler's generic target and carries copies
# of that loop for AVX-512 and AVX2, chosen at load time from the CPU
# (function multi-versioning, x86-64 with GCC or Clang): one binary for
# every x86-64 machine, and on the development machine the fastest choice
# (docs/benchmarks.md). MORTAR_ARCH=native (or any -march value) compiles
# everything for that CPU instead, with its own tuning.
set(MORTAR_ARCH "" CACHE STRING "-march= for libmortar (empty: portable, run-time dispatch)")
if(MORTAR_ARCH)
  target_compile_options(mortar PRIVATE -march=${MORTAR_ARCH})
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(mortar PRIVATE MORTAR_TARGET_CLONES)
endif()

add_executable(lmp-mortar src_extension/lammps/main.cpp)
target_link_libraries(lmp-mortar PRIVATE mortar)
set_target_properties(lmp-mortar PROPERTIES BUILD_RPATH "${CMAKE_CURRENT_BINARY_DIR}")

include(GNUInstallDirs)
# cmake --install: lmp-mortar (and liggghts-mortar) in <prefix>/bin,
# libmortar.so in <prefix>/lib; lmp-mortar finds libmortar through its
# RPATH, python3-lammps users load it by name (ctypes.CDLL("libmortar.so")
# once ldconfig knows <prefix>/lib, as /usr/local/lib on Debian).
set_target_properties(lmp-mortar PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS mortar lmp-mortar)

# LIGGGHTS adapter (Debian's liggghts + libliggghts-dev), built when present.
option(MORTAR_LIGGGHTS "Build the LIGGGHTS adapter when LIGGGHTS is installed" ON)
if(MORTAR_LIGGGHTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src_extension/liggghts/CMakeLists.txt)
  add_subdirectory(src_extension/liggghts)
endif()

option(MORTAR_TESTS "Build and register the tests" ON)
if(MORTAR_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
