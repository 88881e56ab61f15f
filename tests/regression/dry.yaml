# Regression scene "dry" (tests/regression/README.md): five level-set grains of the three primitive
# shapes (two spheres, two ellipsoids, a box) dropped and thrown into a box of five walls whose
# floor moves along -x like a conveyor belt: grains fall, hit the floor, the walls and each other,
# slide and roll with Coulomb friction, and are slowed by global damping.
scene:
  gravity: [0, 0, -9.81]
  material: {density: 2500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800, global_damping: 10}
  shapes:
    ball:  {type: sphere, radius: 0.425e-3, voxels_per_diameter: 16}
    egg:   {type: ellipsoid, semi_axes: [0.6e-3, 0.4e-3, 0.3e-3], voxels_per_diameter: 16}
    brick: {type: box, half_extents: [0.5e-3, 0.4e-3, 0.3e-3], voxels_per_diameter: 16}
  grains:
    - {shape: ball, position: [0.6e-3, 0.75e-3, 0.6e-3], velocity: [0.15, 0, 0]}
    - {shape: ball, position: [2.5e-3, 0.7e-3, 1.6e-3], velocity: [-0.05, 0.02, 0]}
    - {shape: egg, position: [1.7e-3, 0.8e-3, 0.5e-3], orientation: [0.92, 0.2, 0.3, 0.1]}
    - {shape: brick, position: [1.2e-3, 0.7e-3, 1.7e-3], angular_velocity: [0, 30, 10]}
    - {shape: egg, position: [0.7e-3, 0.7e-3, 2.6e-3], orientation: [0.7, 0.0, 0.7, 0.14]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1], velocity: [-0.01, 0, 0]}
    - {name: left, point: [0, 0, 0], normal: [1, 0, 0]}
    - {name: right, point: [3.2e-3, 0, 0], normal: [-1, 0, 0]}
    - {name: front, point: [0, 0, 0], normal: [0, 1, 0]}
    - {name: back, point: [0, 1.5e-3, 0], normal: [0, -1, 0]}
simulate:
  end_time: 0.1
  output_interval: 2.5e-3
  observable_interval: 500
