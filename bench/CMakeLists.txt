# Benchmarks (bench/README.md): programs that write CSV rows, driven by the scripts beside
# them and by `make -C pipelines bench`. Not tests: nothing here is timed by CTest.
add_executable(bench_cfd cfd_cavity_bench.cpp)
target_link_libraries(bench_cfd PRIVATE idem::cfd)
target_compile_definitions(bench_cfd PRIVATE IDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(bench_cfd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The exact EDT against SciPy (bench/edt_vs_scipy.sh).
add_executable(bench_edt bench_edt.cpp)
target_link_libraries(bench_edt PRIVATE idem::image)
set_target_properties(bench_edt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The DEM: throughput on the collapse column beside YADE and LIGGGHTS, time against error and
# stability stress (bench/dem_bench.sh, target bench-dem in pipelines/Makefile).
foreach(b bench_dem bench_dem_accuracy bench_dem_stress)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE idem::dem)
  set_target_properties(${b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()

# edt-build's per-grain pipeline against closed forms, with its time (issue 3, time against error).
add_executable(bench_shape bench_shape.cpp)
target_link_libraries(bench_shape PRIVATE idem::levelset)
set_target_properties(bench_shape PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The CFD-iDEM coupling: a settling sphere's time against error and the stability stress
# (bench/coupling_bench.sh; issue 7).
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE idem::coupling)
set_target_properties(bench_coupling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The decomposed DEM over MPI ranks: strong and weak scaling and the cost model (bench/mpi_scaling.sh;
# issue 8).
add_executable(bench_mpi bench_mpi.cpp)
target_link_libraries(bench_mpi PRIVATE idem::dem idem::cfd MPI::MPI_C)
target_compile_definitions(bench_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
set_target_properties(bench_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# edt-build's resolution control on real-like grains: volume, inertia, sphericity and roundness
# against voxels per diameter, with the per-grain time (bench/edt_resolution.sh, target bench-real;
# issue 17).
add_executable(bench_resolution bench_resolution.cpp)
target_link_libraries(bench_resolution PRIVATE idem::levelset idem::io)
set_target_properties(bench_resolution PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The coupling's solid fraction alone on an assembly in the wet tank: its cost per update and a
# checksum of the result (bench_coverage.cpp's header; bench/README.md).
add_executable(bench_coverage bench_coverage.cpp)
target_link_libraries(bench_coverage PRIVATE idem::coupling)
set_target_properties(bench_coverage PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
