# A level-set sphere (d = 0.85 mm, the paper's grains) dropped 0.1 mm onto a floor; it bounces,
# then rests at the overlap its contact nodes carry (paper's settling damping, 15 1/s).
#   build/bin/simulate configs/scenes/sphere_on_wall.yaml -o sphere.h5
scene:
  gravity: [0, 0, -9.81]
  material: {density: 2500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800,
             global_damping: 15}
  shapes:
    ball: {type: sphere, radius: 0.425e-3, voxels_per_diameter: 20}
  grains:
    - {shape: ball, position: [0, 0, 0.525e-3]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
simulate:
  end_time: 0.2
  output_interval: 1.0e-3
