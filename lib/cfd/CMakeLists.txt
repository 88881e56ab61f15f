# The incompressible fluid on a Cartesian grid (paper §2.3). Stands on core and io alone and
# knows nothing of grains; lib/coupling imposes the grains' rigid-body velocities through
# FluidSolver's velocity constraint and reads its per-cell force density. The solver's private
# pieces are in src/ (solver.hpp lists them); src/*.hpp are internal headers.
# FFTW's MPI library (libfftw3-mpi-dev) for the distributed Poisson solver (poisson_mpi.hpp).
find_library(IDEM_FFTW3_THREADS_LIB NAMES fftw3_threads REQUIRED)
find_library(IDEM_FFTW3_MPI_LIB NAMES fftw3_mpi REQUIRED)
find_path(IDEM_FFTW3_MPI_INCLUDE NAMES fftw3-mpi.h REQUIRED)
idem_module(cfd
  SOURCES src/grid.cpp src/options.cpp src/poisson.cpp src/poisson_mpi.cpp
          src/solver.cpp src/boundaries.cpp src/momentum.cpp src/line_solver.cpp src/time_integration.cpp
          src/projection.cpp src/diagnostics.cpp src/checkpoint.cpp src/slab_comm.cpp
          src/output.cpp src/run.cpp
  DEPENDS idem::io idem::core TBB::tbb
  PRIVATE_DEPENDS ${IDEM_FFTW3_MPI_LIB} ${IDEM_FFTW3_THREADS_LIB} PkgConfig::FFTW3 idem::hdf5 MPI::MPI_C)
target_include_directories(idem_cfd PRIVATE ${IDEM_FFTW3_MPI_INCLUDE})
target_compile_definitions(idem_cfd PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
