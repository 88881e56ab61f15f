# Benchmarks (../shared/DESIGN.md §5): programs that write CSV rows, driven by the scripts beside
# them and by `make -C pipelines bench`. Not tests: nothing here is timed by CTest.
add_executable(bench_cfd cfd_cavity_bench.cpp)
target_link_libraries(bench_cfd PRIVATE idem::cfd)
target_compile_definitions(bench_cfd PRIVATE IDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(bench_cfd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The exact EDT against SciPy (bench/edt_vs_scipy.sh).
add_executable(bench_edt bench_edt.cpp)
target_link_libraries(bench_edt PRIVATE idem::image)
set_target_properties(bench_edt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
