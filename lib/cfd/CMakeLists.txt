# The incompressible fluid on a Cartesian grid (../shared/DESIGN.md §4, paper §2.3). Stands on
# core and io alone and knows nothing of grains; lib/coupling will impose the grains' rigid-body
# velocities through FluidSolver's velocity constraint and read its per-cell force density.
find_library(IDEM_FFTW3_THREADS_LIB NAMES fftw3_threads REQUIRED)
idem_module(cfd
  SOURCES src/grid.cpp src/options.cpp src/poisson.cpp src/solver.cpp src/output.cpp src/run.cpp
  DEPENDS idem::io idem::core TBB::tbb
  PRIVATE_DEPENDS ${IDEM_FFTW3_THREADS_LIB} PkgConfig::FFTW3 idem::hdf5)
