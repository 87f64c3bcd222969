# Read by ctest after the GoogleTest include files of tests/CMakeLists.txt:
# labels of the discovered unit tests (gtest_discover_tests's PROPERTIES
# cannot carry a list such as "unit;quick").
foreach(test_name IN LISTS test_mortar_law_TESTS test_mortar_breaks_TESTS
                          test_mortar_inelastic_TESTS)
  set_tests_properties("${test_name}" PROPERTIES LABELS "unit;quick")
endforeach()
