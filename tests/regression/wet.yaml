# Regression scene "wet" (tests/regression/README.md): three level-set spheres settling in a closed
# box of water (resolved CFD-iDEM, 4 fluid cells per diameter): the lowest lands on the floor, the
# two above land on it and on each other, so grain-grain and grain-wall contacts act together with
# the fluid's loads on the grains and the grains' imposition on the fluid.
scene:
  gravity: [0, 0, -9.81]
  material: {density: 1500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800, global_damping: 15}
  shapes:
    ball: {type: sphere, radius: 1.25e-3, voxels_per_diameter: 12}
  grains:
    - {shape: ball, position: [2.5e-3, 2.5e-3, 1.6e-3]}
    - {shape: ball, position: [3.3e-3, 2.3e-3, 4.4e-3]}
    - {shape: ball, position: [1.8e-3, 2.9e-3, 7.2e-3]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
    - {name: left, point: [0, 0, 0], normal: [1, 0, 0]}
    - {name: right, point: [5.0e-3, 0, 0], normal: [-1, 0, 0]}
    - {name: front, point: [0, 0, 0], normal: [0, 1, 0]}
    - {name: back, point: [0, 5.0e-3, 0], normal: [0, -1, 0]}
  fluid:
    density: 1000
    kinematic_viscosity: 1.0e-6
    box: {min: [0, 0, 0], max: [5.0e-3, 5.0e-3, 1.0e-2]}
    cells: [8, 8, 16]
simulate:
  end_time: 0.12
  output_interval: 4.0e-3
  observable_interval: 300
coupling:
  fluid_output_interval: 0.06
