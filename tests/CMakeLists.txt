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
  if("slow" IN_LIST U_LABELS)
    # Slow validations run as one CTest test per binary: gtest_discover_tests cannot carry a
    # label list through its generated script.
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "unit;${U_LABELS}" TIMEOUT 3600)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endif()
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
idem_unit_test(test_io SOURCES unit/io/test_config.cpp unit/io/test_options.cpp unit/io/test_h5.cpp unit/io/test_atomic.cpp
               DEPENDS idem::io)
idem_unit_test(test_image SOURCES unit/image/test_synthetic_ct.cpp unit/image/test_edt.cpp DEPENDS idem::image)

idem_cli_test(help_version)
idem_cli_test(config_errors)
idem_cli_test(schema_errors)
idem_cli_test(interrupt)
idem_cli_test(sample_reproducible)
idem_unit_test(test_levelset SOURCES unit/levelset/test_grid.cpp DEPENDS idem::levelset)
idem_unit_test(test_dem SOURCES unit/dem/test_contact.cpp unit/dem/test_dynamics.cpp unit/dem/test_run.cpp DEPENDS idem::dem)
idem_unit_test(test_segment SOURCES unit/image/test_segment.cpp DEPENDS idem::image)
idem_cli_test(segment_errors)
idem_cli_test(segment_sample)
idem_unit_test(test_cfd SOURCES unit/cfd/test_poisson.cpp unit/cfd/test_fluid_options.cpp unit/cfd/test_fluid_solver.cpp
               unit/cfd/test_fluid_output.cpp unit/cfd/test_cavity.cpp DEPENDS idem::cfd)
idem_unit_test(test_cfd_slow SOURCES unit/cfd/test_cavity_slow.cpp DEPENDS idem::cfd LABELS slow)
idem_cli_test(fluid_cavity)
idem_cli_test(fluid_xdmf)
idem_cli_test(simulate_wet)
idem_unit_test(test_sweep SOURCES unit/sweep/test_sweep.cpp DEPENDS idem::sweep)
idem_cli_test(sweep_mpi LABELS mpi TIMEOUT 600)
idem_cli_test(sweep_grid LABELS mpi TIMEOUT 600)
idem_cli_test(simulate_mpi LABELS mpi TIMEOUT 600)
idem_cli_test(simulate_mpi_wet LABELS mpi TIMEOUT 600)
# Each runs `mpirun -n 2`: two busy ranks. Declared as two processors, so that `ctest -j2` runs
# nothing beside them (oversubscribed, a 2-rank run took 2.5 times as long as alone: cli.simulate_mpi
# went from about 6 min alone past its 600 s timeout beside the other tests).
set_tests_properties(cli.sweep_mpi cli.sweep_grid cli.simulate_mpi cli.simulate_mpi_wet PROPERTIES PROCESSORS 2)
# The distributed Poisson solver on 2 ranks (its own main initialises MPI).
add_executable(test_poisson_mpi unit/cfd/test_poisson_mpi.cpp)
target_link_libraries(test_poisson_mpi PRIVATE idem::cfd MPI::MPI_C GTest::gtest)
target_compile_definitions(test_poisson_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
add_test(NAME mpi.poisson COMMAND ${MPIEXEC_EXECUTABLE} -n 2 $<TARGET_FILE:test_poisson_mpi>)
set_tests_properties(mpi.poisson PROPERTIES LABELS "unit;mpi" TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set_tests_properties(cli.fluid_xdmf PROPERTIES SKIP_RETURN_CODE 77)
idem_unit_test(test_levelset_shapes SOURCES unit/levelset/test_mass_properties.cpp unit/levelset/test_nodes.cpp
               unit/levelset/test_morphology.cpp unit/levelset/test_grain_files.cpp unit/levelset/test_edt_build.cpp
               unit/levelset/test_real_grains.cpp
               DEPENDS idem::levelset)
idem_cli_test(edt_build)
idem_cli_test(real_scan TIMEOUT 900)
idem_cli_test(edt_build_threads LABELS slow)
idem_cli_test(simulate_dem)
idem_cli_test(simulate_settings)
idem_unit_test(test_analysis SOURCES unit/analysis/test_fit.cpp unit/analysis/test_measures.cpp
               unit/analysis/test_analyze.cpp DEPENDS idem::analysis)
idem_cli_test(analyze)
idem_cli_test(analyze_paraview)
set_tests_properties(cli.analyze_paraview PROPERTIES SKIP_RETURN_CODE 77)
idem_unit_test(test_assembly SOURCES unit/assembly/test_column.cpp unit/assembly/test_selection.cpp DEPENDS idem::assembly idem::dem)
idem_unit_test(test_assembly_slow SOURCES unit/assembly/test_column_slow.cpp DEPENDS idem::assembly LABELS slow)
idem_unit_test(test_coupling SOURCES unit/coupling/test_solid_fraction.cpp unit/coupling/test_rigid_velocity.cpp
               unit/coupling/test_hydrodynamic_force.cpp unit/coupling/test_coupled_step.cpp DEPENDS idem::coupling)
idem_unit_test(test_coupling_slow SOURCES unit/coupling/test_coupled_step_slow.cpp DEPENDS idem::coupling LABELS slow)
idem_unit_test(test_coupling_dkt_slow SOURCES unit/coupling/test_dkt_slow.cpp DEPENDS idem::coupling LABELS slow)
# The simulate layer, and the one coupled loop (the tool's wet run against CoupledRun).
idem_unit_test(test_simulate SOURCES unit/simulate/test_simulate.cpp DEPENDS idem::simulate)
add_dependencies(test_simulate simulate)
# The regression suite: three small runs against stored references (tests/regression/README.md).
add_subdirectory(regression)
# The file contracts (lib/io contracts.hpp) on files made by idem's writers in-process, and on
# copies broken one way at a time; it links idem::dem to make a real run and checkpoint.
idem_unit_test(test_contracts SOURCES unit/io/test_contracts.cpp DEPENDS idem::dem)
# A test helper, not a tool: prints datasets and attributes for the CLI tests' assertions
# (tests/cli/lib.sh: $H5VALUES), so that no test needs Python.
add_executable(h5values helpers/h5values.cpp)
target_link_libraries(h5values PRIVATE idem::io)
set_target_properties(h5values PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-bin)
idem_cli_test(check_files)
idem_unit_test(test_progress SOURCES unit/core/test_progress.cpp DEPENDS idem::core)
# The wet scene runs for 0.15 s and then twice for 0.4 s (the checkpoint restart): about 5 min on
# two busy cores, too close to the default 300 s.
set_tests_properties(cli.simulate_wet PROPERTIES TIMEOUT 600)
