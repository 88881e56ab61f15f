# Where the DEM and the fluid meet (../shared/STYLE.md): the simulate tool's dispatch, and the
# building blocks of the resolved CFD-iDEM coupling of #7 (paper §2.3, eqs. 20-33): the solid
# fraction by sub-cubes and a flood fill, the rigid-body velocity on the covered MAC faces, and
# the hydrodynamic force and torque (momentum exchange, eq. 22; stress integral, eq. 33), and the
# coupled time step (fluid step with the imposition, load, DEM sub-cycles).
idem_module(coupling
  SOURCES src/simulate.cpp src/solid_fraction.cpp src/rigid_velocity.cpp src/hydrodynamic_force.cpp
          src/interpolated_velocity.cpp src/coupled_step.cpp src/wet_run.cpp
  DEPENDS idem::dem idem::cfd idem::io TBB::tbb
  PRIVATE_DEPENDS MPI::MPI_C)
target_compile_definitions(idem_coupling PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
