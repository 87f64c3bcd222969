# LIGGGHTS adapter of the mortar model: fix mortar (bonds created, held and
# broken by the fix itself; LIGGGHTS has no breakable bond styles and no
# create_bonds) and the liggghts-mortar driver (the stock LIGGGHTS command
# line plus these fix styles).  Built only when Debian's liggghts +
# libliggghts-dev (LIGGGHTS-PUBLIC 3.8.0) are installed; otherwise skipped
# with a message.

set(LIGGGHTS_INCLUDE_DIR_HINT "/usr/include/liggghts" CACHE PATH
    "Directory with the LIGGGHTS headers (lammps.h, modify.h, fix.h, ...)")
find_path(LIGGGHTS_INCLUDE_DIR NAMES lammps.h modify.h fix_wall_gran.h
          HINTS ${LIGGGHTS_INCLUDE_DIR_HINT} PATH_SUFFIXES liggghts)
find_library(LIGGGHTS_LIBRARY NAMES liggghts)

if(NOT LIGGGHTS_INCLUDE_DIR OR NOT LIGGGHTS_LIBRARY OR NOT EXISTS "${LIGGGHTS_INCLUDE_DIR}/lammps.h"
   OR NOT EXISTS "${LIGGGHTS_LIBRARY}")
  message(STATUS "mortar: LIGGGHTS headers or library not found "
                 "(headers: ${LIGGGHTS_INCLUDE_DIR}, library: ${LIGGGHTS_LIBRARY}); "
                 "the LIGGGHTS adapter (liggghts-mortar) is not built. "
                 "Install liggghts and libliggghts-dev to build it.")
  return()
endif()
if(NOT EXISTS "${LIGGGHTS_INCLUDE_DIR}/fix_wall_gran.h")
  message(STATUS "mortar: ${LIGGGHTS_INCLUDE_DIR} has lammps.h but is not a LIGGGHTS tree; "
                 "the LIGGGHTS adapter is not built.")
  return()
endif()
message(STATUS "mortar: LIGGGHTS adapter against ${LIGGGHTS_LIBRARY} (headers ${LIGGGHTS_INCLUDE_DIR})")

# The LIGGGHTS headers must not see the LAMMPS ones (same file names), so the
# adapter gets its own targets with only the LIGGGHTS include directory.
add_library(mortar_liggghts STATIC
  fix_mortar_liggghts.cpp
  fix_mortar_bonds_liggghts.cpp
  fix_mortar_history_liggghts.cpp
  particle_damping_liggghts.cpp
  fix_viscous_sphere_liggghts.cpp
  fix_damping_cundall_liggghts.cpp
  mortar_liggghts_register.cpp)
target_include_directories(mortar_liggghts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mortar_liggghts SYSTEM PUBLIC ${LIGGGHTS_INCLUDE_DIR})
target_compile_definitions(mortar_liggghts PUBLIC LAMMPS_SMALLBIG)
target_link_libraries(mortar_liggghts PUBLIC mortar_law mortar_shared ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)
set_target_properties(mortar_liggghts PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The flags of the LAMMPS adapter (see the top-level CMakeLists.txt): the
# shared force loop vectorises and rounds as there (no fast-math).
target_compile_options(mortar_liggghts PRIVATE -Wall -Wextra -Wno-unused-parameter -fno-math-errno
                       -fno-trapping-math -fopenmp-simd -ffp-contract=off)
if(MORTAR_ARCH)
  target_compile_options(mortar_liggghts PRIVATE -march=${MORTAR_ARCH})
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(mortar_liggghts PRIVATE MORTAR_TARGET_CLONES)
endif()

add_executable(liggghts-mortar main.cpp)
target_link_libraries(liggghts-mortar PRIVATE mortar_liggghts)
# next to lmp-mortar: build/liggghts-mortar
set_target_properties(liggghts-mortar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS liggghts-mortar)
