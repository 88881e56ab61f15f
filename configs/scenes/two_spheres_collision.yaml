# Two level-set spheres meeting head-on at 0.2 m/s without damping or gravity: an elastic
# collision (energy and momentum conserved).
scene:
  gravity: [0, 0, 0]
  material: {density: 2500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800,
             global_damping: 0}
  shapes:
    ball: {type: sphere, radius: 0.425e-3}
  grains:
    - {shape: ball, position: [-0.5e-3, 0, 0], velocity: [0.1, 0, 0]}
    - {shape: ball, position: [0.5e-3, 0, 0], velocity: [-0.1, 0, 0]}
simulate:
  end_time: 0.01
  output_interval: 2.0e-4
