# Where the DEM and the fluid meet (../shared/STYLE.md): for now the simulate tool's dispatch;
# the resolved CFD-iDEM coupling (solid fraction, rigid velocities, eq. 33 forces) comes with #7.
idem_module(coupling
  SOURCES src/simulate.cpp
  DEPENDS idem::dem idem::cfd idem::io)
