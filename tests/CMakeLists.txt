# Unit tests of the force law: GoogleTest, no LAMMPS.
find_package(GTest REQUIRED)
add_executable(test_mortar_law unit/test_mortar_law.cpp)
target_link_libraries(test_mortar_law PRIVATE mortar_law GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(test_mortar_law)
add_executable(test_mortar_inelastic unit/test_mortar_inelastic.cpp)
target_link_libraries(test_mortar_inelastic PRIVATE mortar_law GTest::gtest_main)
gtest_discover_tests(test_mortar_inelastic)
# The break bookkeeping both adapters share (needs MPI, one rank).
add_executable(test_mortar_breaks unit/test_mortar_breaks.cpp)
target_link_libraries(test_mortar_breaks PRIVATE mortar_shared GTest::gtest)
gtest_discover_tests(test_mortar_breaks PROPERTIES ENVIRONMENT
                     "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# Their labels (unit, quick) are set by unit/labels.cmake, which ctest reads
# after the discovered tests: gtest_discover_tests cannot pass a list value.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/unit/labels.cmake)

# Labels: every test has `quick` or `slow`, and its group: `unit`, `lammps`,
# `python`, `liggghts`, `reference` (the YAML reference data, which also
# exercise the lammps/python or liggghts routes). `ctest -L quick` is the
# subset for every change (under 2 minutes on a 2-core machine, see
# tests/reference/README.md for how that was measured); `slow` holds the
# experiments, the closed-form verification and the hard cases. A new test file is quick unless
# it is added to MORTAR_SLOW_TESTS.
set(MORTAR_SLOW_TESTS
    # the seed's experiments (small decks)
    lammps.test_experiments_compression lammps.test_experiments_frame
    lammps.test_experiments_rc_wall lammps.test_experiments_scenes
    lammps.test_experiments_wall lammps.test_calibrate_r15   # the r15 tension and compression tests (~45 s)
    lammps.test_rate_quasi_static        # 4 runs of the small r15 specimen (194-313 s in CI: the 0.025 /s pair)
    lammps.test_time_to_solution         # 4 runs of the small r15 specimen, 15 deck errors (30 s at load 3.5, 48 s at 8)
    liggghts.test_compression            # the compression experiment in both engines
    # closed-form verification and hard cases (docs/verification.md): longer
    # runs; a change of the law also shows in the quick reference tests
    lammps.test_verify_elastic lammps.test_verify_energy_order lammps.test_verify_waves
    lammps.test_hard_cases
    liggghts.test_contacts_crosscheck)   # stock contact models of the two engines, no mortar code

function(mortar_labels test_name)
  if(test_name IN_LIST MORTAR_SLOW_TESTS)
    set(speed slow)
  else()
    set(speed quick)
  endif()
  set_tests_properties(${test_name} PROPERTIES LABELS "${speed};${ARGN}")
endfunction()

# LAMMPS, Python and reference-data tests: pytest on Debian's python (it has
# python3-lammps), one ctest entry per test file so that ctest -j spreads them.
set(MORTAR_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with python3-lammps, numpy, pytest")
file(GLOB MORTAR_PYTESTS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_*.py ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_reference_lammps.py)
foreach(test_file ${MORTAR_PYTESTS})
  get_filename_component(test_name ${test_file} NAME_WE)
  get_filename_component(test_dir ${test_file} DIRECTORY)
  get_filename_component(test_group ${test_dir} NAME)
  add_test(NAME ${test_group}.${test_name}
           COMMAND ${MORTAR_PYTHON} -m pytest -q -p no:cacheprovider ${test_file})
  set_tests_properties(${test_group}.${test_name} PROPERTIES
    ENVIRONMENT "MORTAR_LMP=$<TARGET_FILE:lmp-mortar>;MORTAR_LIB=$<TARGET_FILE:mortar>;MORTAR_ROOT=${PROJECT_SOURCE_DIR};MORTAR_LAMMPS_VERSION=${MORTAR_LAMMPS_VERSION};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1"
    TIMEOUT 600)
  if(test_group STREQUAL "reference")
    mortar_labels(${test_group}.${test_name} reference lammps python)
  else()
    mortar_labels(${test_group}.${test_name} ${test_group})
  endif()
endforeach()

# The rate study's 4 runs of the small specimen (two at 0.025 /s) take
# 194-313 s alone in CI, and passed 600 s (the timeout of the others) in a
# ctest -j2 on a machine loaded by two more runs (2026-12-21): more time
# for it alone, not a looser check.
if(TEST lammps.test_rate_quasi_static)
  set_tests_properties(lammps.test_rate_quasi_static PROPERTIES TIMEOUT 1500)
endif()

# LIGGGHTS tests, when the adapter is built.
if(TARGET liggghts-mortar)
  file(GLOB MORTAR_LIGGGHTS_PYTESTS ${CMAKE_CURRENT_SOURCE_DIR}/liggghts/test_*.py
       ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_reference_liggghts.py)
  foreach(test_file ${MORTAR_LIGGGHTS_PYTESTS})
    get_filename_component(test_name ${test_file} NAME_WE)
    get_filename_component(test_dir ${test_file} DIRECTORY)
    get_filename_component(test_group ${test_dir} NAME)
    add_test(NAME ${test_group}.${test_name}
             COMMAND ${MORTAR_PYTHON} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(${test_group}.${test_name} PROPERTIES
      ENVIRONMENT "MORTAR_LIGGGHTS=$<TARGET_FILE:liggghts-mortar>;MORTAR_LMP=$<TARGET_FILE:lmp-mortar>;MORTAR_ROOT=${PROJECT_SOURCE_DIR};MORTAR_LAMMPS_VERSION=${MORTAR_LAMMPS_VERSION};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1"
      TIMEOUT 900)
    if(test_group STREQUAL "reference")
      mortar_labels(${test_group}.${test_name} reference liggghts)
    else()
      mortar_labels(${test_group}.${test_name} liggghts)
    endif()
  endforeach()
endif()
