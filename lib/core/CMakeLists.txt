configure_file(include/idem/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/idem/core/version.hpp @ONLY)
idem_module(core
  SOURCES src/strings.cpp src/log.cpp src/interrupt.cpp src/progress.cpp src/cli.cpp
          src/parallel.cpp src/mpi_env.cpp
  DEPENDS TBB::tbb Threads::Threads
  PRIVATE_DEPENDS MPI::MPI_C)
target_compile_definitions(idem_core PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_include_directories(idem_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)
