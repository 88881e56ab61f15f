# Test suite. Labels: unit (in-process, fast), cli (runs the real tools), slow (long validations,
# excluded from the default run; `scripts/test.sh --all` or `ctest -L slow` runs them).
find_package(GTest REQUIRED)
include(GoogleTest)

function(idem_unit_test name)
  cmake_parse_arguments(U "" "" "SOURCES;DEPENDS;LABELS" ${ARGN})
  add_executable(${name} ${U_SOURCES})
  target_link_libraries(${name} PRIVATE ${U_DEPENDS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE IDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             IDEM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(labels unit ${U_LABELS})
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

# A shell test running the built tools: tests/cli/NAME.sh BIN_DIR SOURCE_DIR WORK_DIR
function(idem_cli_test name)
  cmake_parse_arguments(C "" "TIMEOUT" "LABELS" ${ARGN})
  set(work ${CMAKE_BINARY_DIR}/test-work/${name})
  add_test(NAME cli.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} ${work})
  if(NOT C_TIMEOUT)
    set(C_TIMEOUT 300)
  endif()
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli;${C_LABELS}" TIMEOUT ${C_TIMEOUT})
endfunction()

idem_unit_test(test_core SOURCES unit/core/test_strings.cpp unit/core/test_cli.cpp unit/core/test_random.cpp
               DEPENDS idem::core)
idem_unit_test(test_io SOURCES unit/io/test_config.cpp unit/io/test_h5.cpp unit/io/test_atomic.cpp
               DEPENDS idem::io)
idem_unit_test(test_image SOURCES unit/image/test_synthetic_ct.cpp unit/image/test_edt.cpp DEPENDS idem::image)

idem_cli_test(help_version)
idem_cli_test(config_errors)
idem_cli_test(schema_errors)
idem_cli_test(interrupt)
idem_cli_test(sample_reproducible)
idem_unit_test(test_levelset SOURCES unit/levelset/test_grid.cpp DEPENDS idem::levelset)
