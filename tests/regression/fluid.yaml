# Regression scene "fluid" (tests/regression/README.md): the fluid alone, a closed 3D lid-driven
# cavity (a unit cube of 10³ cells, no-slip walls) whose lid z+ moves diagonally in x and y at
# Re = U L / ν = 100: the RK3 steps, the viscous terms, the FFT pressure projection with walls on
# every face and the automatic time step, over about fifty steps.
scene:
  fluid:
    density: 1.0
    kinematic_viscosity: 0.01
    box: {min: [0, 0, 0], max: [1, 1, 1]}
    cells: [10, 10, 10]
    boundaries: {x-: wall, x+: wall, y-: wall, y+: wall, z-: wall,
                 z+: {type: wall, velocity: [0.8, 0.6, 0]}}
simulate:
  end_time: 2.5
  output_interval: 1.25
