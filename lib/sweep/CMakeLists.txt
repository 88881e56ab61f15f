# sweep: the M01–M20 dry and wet collapse sweep over MPI ranks (issue 8), each rank taking whole
# runs, then analyze on rank 0. Stands on coupling (simulate's work) and analysis (analyze's).
idem_module(sweep
  SOURCES src/sweep.cpp
  DEPENDS idem::simulate idem::analysis idem::io idem::core
  PRIVATE_DEPENDS MPI::MPI_C)
target_compile_definitions(idem_sweep PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
