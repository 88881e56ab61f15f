# One of each primitive falling into a box: a sphere, an ellipsoid and a brick.
scene:
  gravity: [0, 0, -9.81]
  material: {density: 2500, friction: 0.5, normal_stiffness: 2000, global_damping: 20}
  shapes:
    ball:  {type: sphere, radius: 0.425e-3}
    egg:   {type: ellipsoid, semi_axes: [0.6e-3, 0.4e-3, 0.3e-3]}
    brick: {type: box, half_extents: [0.5e-3, 0.4e-3, 0.3e-3]}
  grains:
    - {shape: ball, position: [0.6e-3, 0.6e-3, 0.6e-3]}
    - {shape: egg, position: [1.9e-3, 0.6e-3, 0.9e-3], orientation: [0.92, 0.2, 0.3, 0.1]}
    - {shape: brick, position: [1.2e-3, 0.6e-3, 2.0e-3], angular_velocity: [0, 30, 0]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
    - {name: left, point: [0, 0, 0], normal: [1, 0, 0]}
    - {name: right, point: [2.6e-3, 0, 0], normal: [-1, 0, 0]}
    - {name: front, point: [0, 0, 0], normal: [0, 1, 0]}
    - {name: back, point: [0, 1.2e-3, 0], normal: [0, -1, 0]}
simulate:
  end_time: 0.05
  output_interval: 1.0e-3
