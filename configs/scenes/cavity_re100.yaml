# Lid-driven square cavity at Re = U L / ν = 100 (Ghia, Ghia & Shin 1982), run as the fluid alone:
#   build/bin/simulate configs/scenes/cavity_re100.yaml -o out/cavity_re100.h5
# A unit box in x and z, one cell thick and periodic in y (a 2D flow); the lid z+ moves at 1 m/s
# along x. From t ≈ 18 s the flow is steady (max|∂u/∂t| < 1e-5 m/s²); the centreline velocities
# then match Ghia's within 0.005 (u) and 0.009 m/s (v) on this 128² grid, about what Ghia's own
# table is off by (tests/unit/cfd/test_cavity.cpp). To stop at steady state, add
#   --set scene.fluid.steady_tolerance=1e-5
scene:
  fluid:
    density: 1.0
    kinematic_viscosity: 0.01            # Re = 1 m/s × 1 m / ν = 100
    box: {min: [0, 0, 0], max: [1, 0.0078125, 1]}   # y: one cell of the same size
    cells: [128, 1, 128]
    boundaries: {x-: wall, x+: wall, y-: periodic, y+: periodic,
                 z-: wall, z+: {type: wall, velocity: [1, 0, 0]}}
simulate:
  end_time: 30.0
  time_step: auto
  output_interval: 1.0
