# Four spheres settling in a closed box of water, two of them onto each other: the wet scene of
# tests/cli/simulate_mpi_wet.sh. 48 cell planes along z (two z-slabs of 24 on 2 ranks), the
# spheres start on both sides of the cut, and one crosses it on the way down.
scene:
  gravity: [0, 0, -9.81]
  material: {density: 1500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800,
             global_damping: 15}
  shapes:
    ball: {type: sphere, radius: 1.25e-3, voxels_per_diameter: 12}
  grains:
    - {shape: ball, position: [5.0e-3, 5.0e-3, 3.0e-3]}
    - {shape: ball, position: [4.0e-3, 5.5e-3, 9.0e-3]}
    - {shape: ball, position: [6.0e-3, 4.5e-3, 10.5e-3]}
    - {shape: ball, position: [5.2e-3, 5.0e-3, 13.0e-3]}
  walls:
    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
  fluid:
    density: 1000
    kinematic_viscosity: 1.0e-6
    box: {min: [0, 0, 0], max: [0.01, 0.01, 0.02]}
    cells: [24, 24, 48]
simulate:
  end_time: 0.2
  output_interval: 2.0e-3
coupling:
  fluid_output_interval: 0.01
