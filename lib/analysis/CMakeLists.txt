# analysis: runout, displacements, energies and fits of collapse runs; their plots (PLplot) and
# ParaView series. Stands on core and io only: it reads run files, never the DEM itself.
idem_module(analysis
  SOURCES src/run_data.cpp src/measures.cpp src/fit.cpp src/figures.cpp src/paraview.cpp
          src/analyze.cpp
  DEPENDS idem::io idem::core)
