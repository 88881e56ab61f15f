idem_module(dem
  SOURCES src/shape.cpp src/contact.cpp src/engine.cpp src/timestep.cpp src/run.cpp src/scene.cpp src/domain.cpp
  DEPENDS idem::levelset idem::io TBB::tbb
  PRIVATE_DEPENDS MPI::MPI_C)
target_compile_definitions(idem_dem PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
