# Where the DEM and the fluid meet (paper §2.3, eqs. 20-33): the solid fraction by sub-cubes and
# a flood fill, the rigid-body velocity on the covered MAC faces, the hydrodynamic force and
# torque (momentum exchange, eq. 22; stress integral, eq. 33), the fluid half of the coupled step
# (FluidCoupling: the fluid step with the imposition, and the load) and the coupled time loop
# (CoupledRun: the fluid step over k DEM steps of dem::Runner, output and checkpoints).
idem_module(coupling
  SOURCES src/solid_fraction.cpp src/rigid_velocity.cpp src/hydrodynamic_force.cpp
          src/interpolated_velocity.cpp src/coupled_step.cpp src/coupled_run.cpp
  DEPENDS idem::dem idem::cfd idem::io TBB::tbb
  PRIVATE_DEPENDS MPI::MPI_C)
target_compile_definitions(idem_coupling PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
